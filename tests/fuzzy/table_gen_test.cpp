// Compiling the design into the look-up table, and what the table satisfies.

#include "fbsched/fuzzy/table_gen.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "fbsched/fuzzy/design.hpp"
#include "fbsched/sched/policies.hpp"
#include "test_support.hpp"

namespace fbsched::fuzzy {
namespace {

using sched::LookupTable;

// The shipped design (data/fuzzy/paper.fll) and the earlier one kept as the
// named variant data/fuzzy/paper-even.fll, each compiled once.
template <bool Even>
class GeneratedTableOf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Design d = Even ? Design::load(test::shipped("paper-even.fll")) : Design::paper();
    generated_ = new GeneratedTable(generate_table(d));
  }
  static void TearDownTestSuite() {
    delete generated_;
    generated_ = nullptr;
  }
  static const GeneratedTable& g() { return *generated_; }

 private:
  static inline GeneratedTable* generated_ = nullptr;
};
using GeneratedPaperTable = GeneratedTableOf<false>;
using GeneratedEvenTable = GeneratedTableOf<true>;

TEST(RoundOutput, RoundsHalfUpAfterSnappingNearTies) {
  EXPECT_EQ(round_output(0.5), 1);
  EXPECT_EQ(round_output(-0.5), 0);
  EXPECT_EQ(round_output(0.4999998), 1);  // a tie as fuzzylite integrates it
  EXPECT_EQ(round_output(-0.4999998), 0);
  EXPECT_EQ(round_output(0.4985), 0);  // beyond the tolerance: not a tie
  EXPECT_EQ(round_output(1.484852), 1);
  EXPECT_EQ(round_output(2.5), 3);
  EXPECT_EQ(round_output(-2.5), -2);
  EXPECT_EQ(round_output(-2.51), -3);
  EXPECT_EQ(round_output(6.222), 6);
  EXPECT_EQ(round_output(9.0), 7);
  EXPECT_EQ(round_output(-9.0), -7);
  EXPECT_EQ(round_output(std::nan("")), 0);
}

// Issue 15's acceptance: the exact match count of the shipped design and
// its residual cells, (e, ec, Table 2, generated).
TEST_F(GeneratedPaperTable, MatchesPaperTable2InExactly167Of169Cells) {
  const Comparison c = compare(g(), LookupTable::paper());
  EXPECT_EQ(c.matches, 167);
  EXPECT_EQ(c.max_abs_diff, 1);
  std::vector<std::array<int, 4>> residual;
  for (const Mismatch& m : c.mismatches)
    residual.push_back({m.qe, m.qec, m.reference, m.generated});
  const std::vector<std::array<int, 4>> expected{{-1, 5, 0, -1}, {5, -4, 0, -1}};
  EXPECT_EQ(residual, expected);
}

TEST_F(GeneratedPaperTable, IsTheDocumentedTable) {
  EXPECT_EQ(g().table, test::expected_generated_table());
}

TEST_F(GeneratedPaperTable, ResidualsAreTheMirrorAggregateOfCellsThatMatch) {
  // (-2, 4) and (4, -5) hold PS at 2/3 with ZE and NS at 1/3, centroid
  // +7/13, and Table 2 has 1; (-1, 5) and (5, -4) hold the mirror image,
  // centroid -7/13, and Table 2 has 0. With output terms symmetric about 0 both
  // can match only if the centroid is exactly 1/2 (the even design's tie).
  for (const auto& [qe, qec] : std::set<std::pair<int, int>>{{-2, 4}, {4, -5}}) {
    EXPECT_NEAR(g().raw_at(qe, qec), 7.0 / 13.0, 1e-5);
    EXPECT_EQ(g().table.at(qe, qec), 1);
  }
  for (const Mismatch& m : compare(g(), LookupTable::paper()).mismatches)
    EXPECT_NEAR(m.raw, -7.0 / 13.0, 1e-5) << m.qe << "," << m.qec;
}

TEST_F(GeneratedPaperTable, FourteenTieCellsRoundHalfUpAsThePaperDoes) {
  // PS at 2/3 with ZE at 1/3 has its centre of gravity exactly at 3/2 when the
  // output half-width is 14/5; Table 2 has 2 there, and -1 at the mirror cells.
  const std::set<std::pair<int, int>> plus{{-3, 4}, {-2, 3}, {0, -2}, {1, -3},
                                           {1, -2}, {3, -5}, {4, -6}};
  const std::set<std::pair<int, int>> minus{{-1, 6}, {0, 5},  {2, 2}, {2, 3},
                                            {3, 2},  {5, -3}, {6, -4}};
  const LookupTable paper = LookupTable::paper();
  std::set<std::pair<int, int>> ties;
  for (int qe = -6; qe <= 6; ++qe)
    for (int qec = -6; qec <= 6; ++qec) {
      const double x = g().raw_at(qe, qec);
      if (std::abs(x - (std::floor(x) + 0.5)) < kTieTolerance) ties.insert({qe, qec});
    }
  std::set<std::pair<int, int>> all = plus;
  all.insert(minus.begin(), minus.end());
  EXPECT_EQ(ties, all);
  for (const auto& [qe, qec] : plus) {
    EXPECT_NEAR(g().raw_at(qe, qec), 1.5, 1e-5);
    EXPECT_EQ(g().table.at(qe, qec), 2);
    EXPECT_EQ(paper.at(qe, qec), 2);
  }
  for (const auto& [qe, qec] : minus) {
    EXPECT_NEAR(g().raw_at(qe, qec), -1.5, 1e-5);
    EXPECT_EQ(g().table.at(qe, qec), -1);
    EXPECT_EQ(paper.at(qe, qec), -1);
  }
}

TEST_F(GeneratedPaperTable, CornersAreTheSingleRuleCentroids) {
  // Only one rule fires at a corner, so the output is one clipped term.
  EXPECT_NEAR(g().raw_at(-6, -6), 7.0 - 2.8 / 3.0, 1e-4);  // PB, half a triangle
  EXPECT_NEAR(g().raw_at(6, 6), -(7.0 - 2.8 / 3.0), 1e-4);
  EXPECT_NEAR(g().raw_at(-6, 6), 14798.0 / 3195.0, 1e-4);  // PM, its tail beyond 7 cut
  EXPECT_NEAR(g().raw_at(6, -6), 0.0, 1e-9);               // ZE
  EXPECT_NEAR(g().raw_at(0, 0), 0.0, 1e-9);
}

// The earlier design, kept as the named variant paper-even.fll.
TEST_F(GeneratedEvenTable, MatchesPaperTable2InExactly162Of169Cells) {
  const Comparison c = compare(g(), LookupTable::paper());
  EXPECT_EQ(c.matches, 162);
  EXPECT_EQ(c.mismatches.size(), 7u);
  EXPECT_EQ(c.max_abs_diff, 1);
}

TEST_F(GeneratedEvenTable, IsTheDocumentedTable) {
  EXPECT_EQ(g().table, test::expected_even_table());
}

TEST_F(GeneratedEvenTable, EveryMismatchIsOneBelowThePaperWithCentroid49Over33) {
  // All seven are the same aggregate: PS clipped at 2/3 with ZE clipped at
  // 1/3, whose exact centre of gravity is 49/33 = 1.4848; the paper has 2.
  const std::set<std::pair<int, int>> expected{{-3, 4}, {-2, 3}, {0, -2}, {1, -3},
                                               {1, -2}, {3, -5}, {4, -6}};
  std::set<std::pair<int, int>> cells;
  for (const Mismatch& m : compare(g(), LookupTable::paper()).mismatches) {
    cells.insert({m.qe, m.qec});
    EXPECT_EQ(m.reference, 2);
    EXPECT_EQ(m.generated, 1);
    EXPECT_EQ(m.generated - m.reference, -1);
    EXPECT_NEAR(m.raw, 49.0 / 33.0, 1e-5);
  }
  EXPECT_EQ(cells, expected);
}

TEST_F(GeneratedEvenTable, TieCellsRoundHalfUpAsThePaperDoes) {
  // Exact centroid +-1/2 (verified by hand); Table 2 has 1 and 0 there.
  EXPECT_NEAR(g().raw_at(-2, 4), 0.5, 1e-5);
  EXPECT_NEAR(g().raw_at(4, -5), 0.5, 1e-5);
  EXPECT_NEAR(g().raw_at(-1, 5), -0.5, 1e-5);
  EXPECT_NEAR(g().raw_at(5, -4), -0.5, 1e-5);
  const LookupTable paper = LookupTable::paper();
  for (const auto& [qe, qec] : std::set<std::pair<int, int>>{{-2, 4}, {4, -5}, {-1, 5}, {5, -4}})
    EXPECT_EQ(g().table.at(qe, qec), paper.at(qe, qec)) << qe << "," << qec;
}

TEST_F(GeneratedEvenTable, CornersAreTheSingleRuleCentroids) {
  EXPECT_NEAR(g().raw_at(-6, -6), 7.0 - 7.0 / 9.0, 1e-4);  // PB, half a triangle
  EXPECT_NEAR(g().raw_at(-6, 6), 14.0 / 3.0, 1e-4);        // PM
}

// Table 1 as numbers: NB..PB -> -3..3 for RF, -2..2 for E and EC.
std::map<std::pair<int, int>, int> numeric_rules(const Design& d) {
  const auto index = [](const std::vector<std::string>& terms, const std::string& t) {
    return static_cast<int>(std::find(terms.begin(), terms.end(), t) - terms.begin());
  };
  std::map<std::pair<int, int>, int> out;
  for (const auto& r : d.rules())
    out[{index(d.terms("E"), r.e) - 2, index(d.terms("EC"), r.ec) - 2}] =
        index(d.terms("RF"), r.rf) - 3;
  return out;
}

TEST(PaperRuleBase, IsNotAntisymmetricInTenOfItsTwelveMirrorPairs) {
  const auto rules = numeric_rules(Design::paper());
  std::set<std::pair<int, int>> broken;
  for (const auto& [cell, rf] : rules)
    if (rules.at({-cell.first, -cell.second}) != -rf) broken.insert(cell);
  // Written (E, EC) with NB = -2 ... PB = 2; each pair appears with its mirror.
  const std::set<std::pair<int, int>> expected{
      {-2, 0}, {2, 0}, {-2, 1}, {2, -1}, {-2, 2}, {2, -2}, {-1, -2}, {1, 2}, {-1, -1}, {1, 1},
      {-1, 0}, {1, 0}, {-1, 1}, {1, -1}, {-1, 2}, {1, -2}, {0, -2},  {0, 2}, {0, -1},  {0, 1}};
  EXPECT_EQ(broken, expected);
}

// The property that does hold: wherever every rule that fires has an
// antisymmetric mirror, output(-e, -ec) = -output(e, ec), in the raw
// centroid, the generated table and the paper's Table 2 alike; nowhere else.
TEST_F(GeneratedPaperTable, IsAntisymmetricExactlyWhereOnlyAntisymmetricRulesFire) {
  const Design d = Design::paper();
  const auto rules = numeric_rules(d);
  const std::vector<std::string> in = d.terms("E");
  std::set<std::pair<int, int>> only_antisymmetric_fire;
  for (int qe = -6; qe <= 6; ++qe)
    for (int qec = -6; qec <= 6; ++qec) {
      bool all = true;
      for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b) {
          const double w = std::min(d.membership("E", in[static_cast<unsigned>(a + 2)], qe),
                                    d.membership("EC", in[static_cast<unsigned>(b + 2)], qec));
          if (w > 0.0 && rules.at({-a, -b}) != -rules.at({a, b})) all = false;
        }
      if (all) only_antisymmetric_fire.insert({qe, qec});
    }
  const std::set<std::pair<int, int>> expected{{-6, -6}, {-6, -5}, {-6, -4}, {-6, -3}, {0, 0},
                                               {6, 3},   {6, 4},   {6, 5},   {6, 6}};
  EXPECT_EQ(only_antisymmetric_fire, expected);

  const LookupTable paper = LookupTable::paper();
  std::set<std::pair<int, int>> raw_odd, table_odd, paper_odd;
  for (int qe = -6; qe <= 6; ++qe)
    for (int qec = -6; qec <= 6; ++qec) {
      if (std::abs(g().raw_at(qe, qec) + g().raw_at(-qe, -qec)) < 1e-9) raw_odd.insert({qe, qec});
      if (g().table.at(qe, qec) == -g().table.at(-qe, -qec)) table_odd.insert({qe, qec});
      if (paper.at(qe, qec) == -paper.at(-qe, -qec)) paper_odd.insert({qe, qec});
    }
  EXPECT_EQ(raw_odd, expected);
  EXPECT_EQ(table_odd, expected);
  EXPECT_EQ(paper_odd, expected);
}

TEST_F(GeneratedPaperTable, TableLookupEqualsEvaluatingTheDesignAndRoundingAtAll169Pairs) {
  Design d = Design::paper();
  sched::PolicySpec spec;
  spec.name = "ffs";
  sched::FuzzyTablePolicy ffs(spec, g().table);
  for (int qe = -6; qe <= 6; ++qe)
    for (int qec = -6; qec <= 6; ++qec) {
      // Two invocations: e(j-1) = e - ec, then e = qe / GE with ec = qec / GEC.
      const double e = qe / spec.ge;
      const double ec = qec / spec.gec;
      ffs.reset();
      (void)ffs.rescale(test::obs(spec.u_ref - (e - ec)));
      const double eta = ffs.rescale(test::obs(spec.u_ref - e, 1));
      const double expected = 1.0 + spec.grf * round_output(d.evaluate(qe, qec));
      EXPECT_DOUBLE_EQ(eta, expected) << "e=" << qe << " ec=" << qec;
    }
}

TEST_F(GeneratedPaperTable, SavedTableLoadsBackIdentically) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("fbsched-fuzzy-generated-test-" + std::to_string(::getpid()) + ".txt");
  g().table.save(file, "test");
  EXPECT_EQ(LookupTable::load(file), g().table);
  std::filesystem::remove(file);
}

TEST(GeneratedFisTable, EqualsTheFllTable) {
  Design fis = Design::load(test::shipped("paper.fis"));
  EXPECT_EQ(generate_table(fis).table, test::expected_generated_table());
  Design even = Design::load(test::shipped("paper-even.fis"));
  EXPECT_EQ(generate_table(even).table, test::expected_even_table());
}

TEST(Quantisation, SaturatesBeyondPlusMinus0Point3) {
  EXPECT_EQ(sched::quantise(0.3, 20.0, 6), 6);
  EXPECT_EQ(sched::quantise(0.31, 20.0, 6), 6);
  EXPECT_EQ(sched::quantise(0.85, 20.0, 6), 6);
  EXPECT_EQ(sched::quantise(-0.3, 20.0, 6), -6);
  EXPECT_EQ(sched::quantise(-1.0, 20.0, 6), -6);
  EXPECT_EQ(sched::quantise(0.274, 20.0, 6), 5);
  EXPECT_EQ(sched::quantise(0.275, 20.0, 6), 6);
}

TEST(Quantisation, RoundsHalfAwayFromZeroAtThePlusMinus0Point025Boundaries) {
  EXPECT_EQ(sched::quantise(0.025, 20.0, 6), 1);
  EXPECT_EQ(sched::quantise(-0.025, 20.0, 6), -1);
  EXPECT_EQ(sched::quantise(0.0249, 20.0, 6), 0);
  EXPECT_EQ(sched::quantise(-0.0249, 20.0, 6), 0);
  EXPECT_EQ(sched::quantise(0.075, 20.0, 6), 2);
  EXPECT_EQ(sched::quantise(0.0749, 20.0, 6), 1);
}

TEST(Quantisation, PolicySeesBoundaryUtilisationsAsTheTableCellsTheyQuantiseTo) {
  // e = 0.85 - 0.825 = 0.025 + 2e-17 -> qe = 1; e = -0.025 - 2e-17 -> qe = -1.
  sched::PolicySpec spec;
  const LookupTable paper = LookupTable::paper();
  sched::FuzzyTablePolicy ffs(spec, paper);
  EXPECT_DOUBLE_EQ(ffs.rescale(test::obs(0.825)), 1.0 + paper.at(1, 0) / 14.0);
  ffs.reset();
  EXPECT_DOUBLE_EQ(ffs.rescale(test::obs(0.875)), 1.0 + paper.at(-1, 0) / 14.0);
  ffs.reset();
  // Idle CPU: e = 0.85 saturates at qe = 6 -> Table 2 gives -5, eta = 9/14.
  EXPECT_DOUBLE_EQ(ffs.rescale(test::obs(0.0)), 1.0 - 5.0 / 14.0);
  // Then a jump to full load: e = -0.15 (qe = -3), ec = -1.0 saturates at -6.
  EXPECT_DOUBLE_EQ(ffs.rescale(test::obs(1.0, 1)), 1.0 + 6.0 / 14.0);
}

TEST(TableFileErrors, WrongShapeOrValueGivesAnErrorNamingFileAndLine) {
  const auto message = [](const std::string& name) -> std::string {
    try {
      (void)LookupTable::load(test::fixture(name));
    } catch (const sched::TableError& e) {
      return e.what();
    }
    return "loaded";
  };
  const std::string dir = test::fixture("").string();
  EXPECT_EQ(message("table-12-rows.txt"),
            dir + "table-12-rows.txt: table has 12 rows, expected 13");
  EXPECT_EQ(message("table-14-columns.txt"), dir + "table-14-columns.txt:2: more than 13 columns");
  EXPECT_EQ(message("table-out-of-range.txt"),
            dir + "table-out-of-range.txt:2: entry 8 outside -7..7");
}

}  // namespace
}  // namespace fbsched::fuzzy
