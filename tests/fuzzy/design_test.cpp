// Loading and validating fuzzy designs (FLL and MATLAB FIS).

#include "fbsched/fuzzy/design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fbsched::fuzzy {
namespace {

using test::fixture;
using test::shipped;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Loads a design that must fail and returns the error message.
std::string error_of(const std::filesystem::path& file) {
  try {
    (void)Design::load(file);
  } catch (const DesignError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " loaded without error";
  return {};
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(FuzzyDesign, PaperDesignHasTheRulesOfTable1) {
  const Design d = Design::paper();
  // Table 1, rows E = NB..PB, columns EC = NB..PB.
  const std::vector<std::vector<std::string>> table1{{"PB", "PB", "PB", "PB", "PM"},
                                                     {"PB", "PB", "PM", "PS", "ZE"},
                                                     {"PM", "PS", "ZE", "ZE", "NS"},
                                                     {"PS", "ZE", "ZE", "NS", "NM"},
                                                     {"ZE", "NS", "NM", "NB", "NB"}};
  const std::vector<std::string> in{"NB", "NS", "ZE", "PS", "PB"};
  const auto rules = d.rules();
  ASSERT_EQ(rules.size(), 25u);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 5; ++j) {
      const auto& r = rules[5 * i + j];
      EXPECT_EQ(r.e, in[i]);
      EXPECT_EQ(r.ec, in[j]);
      EXPECT_EQ(r.rf, table1[i][j]) << "E is " << in[i] << ", EC is " << in[j];
    }
}

TEST(FuzzyDesign, PaperDesignUsesTrianglesEvery7Over3WithHalfWidth14Over5OnTheQuantisedUniverses) {
  const Design d = Design::paper();
  EXPECT_EQ(d.range("E"), std::make_pair(-6.0, 6.0));
  EXPECT_EQ(d.range("EC"), std::make_pair(-6.0, 6.0));
  EXPECT_EQ(d.range("RF"), std::make_pair(-7.0, 7.0));
  EXPECT_EQ(d.terms("E"), (std::vector<std::string>{"NB", "NS", "ZE", "PS", "PB"}));
  EXPECT_EQ(d.terms("RF"), (std::vector<std::string>{"NB", "NM", "NS", "ZE", "PS", "PM", "PB"}));
  EXPECT_DOUBLE_EQ(d.membership("E", "NS", -3.0), 1.0);
  EXPECT_DOUBLE_EQ(d.membership("E", "NS", -2.0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(d.membership("E", "NB", -6.0), 1.0);
  EXPECT_DOUBLE_EQ(d.membership("EC", "ZE", 3.0), 0.0);
  EXPECT_DOUBLE_EQ(d.membership("RF", "PM", 14.0 / 3.0), 1.0);
  EXPECT_DOUBLE_EQ(d.membership("RF", "PB", 7.0), 1.0);
  EXPECT_NEAR(d.membership("RF", "PS", 3.5), 1.0 - (3.5 - 7.0 / 3.0) / 2.8, 1e-12);
  EXPECT_NEAR(d.membership("RF", "ZE", 2.8), 0.0, 1e-12);
  EXPECT_NEAR(d.membership("RF", "ZE", 1.4), 0.5, 1e-12);
  EXPECT_EQ(d.defuzzifier(), std::make_pair(std::string("Centroid"), 1000));
}

TEST(FuzzyDesign, EvenVariantKeepsTheEarlierHalfWidth7Over3) {
  const Design d = Design::load(shipped("paper-even.fll"));
  EXPECT_EQ(d.rules().size(), 25u);
  EXPECT_DOUBLE_EQ(d.membership("RF", "PM", 14.0 / 3.0), 1.0);
  EXPECT_DOUBLE_EQ(d.membership("RF", "PB", 7.0), 1.0);
  EXPECT_NEAR(d.membership("RF", "PS", 3.5), 0.5, 1e-12);
  EXPECT_EQ(d.defuzzifier(), std::make_pair(std::string("Centroid"), 1000));
}

TEST(FuzzyDesign, FisVersionOfThePaperDesignGivesTheSameCentroidsUpToResolution) {
  Design fll = Design::paper();
  Design fis = Design::load(shipped("paper.fis"));
  // MATLAB files carry no resolution; fuzzylite's importer uses 100 points.
  EXPECT_EQ(fis.defuzzifier(), std::make_pair(std::string("Centroid"), 100));
  EXPECT_EQ(fis.rules().size(), 25u);
  for (int e = -6; e <= 6; ++e)
    for (int ec = -6; ec <= 6; ++ec)
      EXPECT_NEAR(fis.evaluate(e, ec), fll.evaluate(e, ec), 2e-3) << e << "," << ec;
  Design even_fll = Design::load(shipped("paper-even.fll"));
  Design even_fis = Design::load(shipped("paper-even.fis"));
  for (int e = -6; e <= 6; ++e)
    for (int ec = -6; ec <= 6; ++ec)
      EXPECT_NEAR(even_fis.evaluate(e, ec), even_fll.evaluate(e, ec), 2e-3) << e << "," << ec;
}

TEST(FuzzyDesign, EvaluateSaturatesInputsOutsideTheUniverse) {
  Design d = Design::paper();
  EXPECT_DOUBLE_EQ(d.evaluate(40.0, -9.0), d.evaluate(6.0, -6.0));
  EXPECT_DOUBLE_EQ(d.evaluate(std::nan(""), 0.0), d.evaluate(0.0, 0.0));
}

TEST(FuzzyDesign, CloneIsIndependentOfTheOriginal) {
  Design a = Design::paper();
  Design b = a.clone();
  const double at_corner = a.evaluate(-6, -6);
  EXPECT_NEAR(b.evaluate(6, 6), -at_corner, 1e-12);
  EXPECT_DOUBLE_EQ(a.evaluate(-6, -6), at_corner);
}

TEST(FuzzyDesign, FllTextLoadsUnderTheGivenSourceName) {
  const Design d = Design::from_fll(slurp(shipped("paper.fll")), "inline");
  EXPECT_EQ(d.source(), "inline");
}

TEST(FuzzyDesignErrors, MissingFileNamesTheFile) {
  const std::string msg = error_of("/nonexistent/design.fll");
  EXPECT_EQ(msg, "/nonexistent/design.fll: cannot open design file (no such file or unreadable)");
}

TEST(FuzzyDesignErrors, UnknownExtensionIsRejected) {
  const std::string msg = error_of(fixture("table-12-rows.txt"));
  EXPECT_TRUE(contains(msg, "unknown design format '.txt' (expected .fll or .fis)")) << msg;
}

TEST(FuzzyDesignErrors, MalformedFllNamesTheFileAndTheProblem) {
  const auto file = fixture("syntax-error.fll");
  const std::string msg = error_of(file);
  EXPECT_EQ(msg, file.string() +
                     ": [import error] key <Garbage> not recognized in pair "
                     "<Garbage:this is not a block>");
}

TEST(FuzzyDesignErrors, UnknownMembershipFunctionIsReported) {
  const std::string msg = error_of(fixture("unknown-term-type.fll"));
  EXPECT_TRUE(contains(msg, "constructor of Term <Wobble> not registered")) << msg;
}

TEST(FuzzyDesignErrors, RuleThatCannotBeParsedIsReportedWithItsText) {
  const std::string msg = error_of(fixture("unloadable-rule.fll"));
  EXPECT_TRUE(contains(msg, "rule cannot be loaded: 'if E is NB and XX is NB then RF is PB'"))
      << msg;
}

TEST(FuzzyDesignErrors, MissingRuleInFllIsDetected) {
  const auto file = fixture("missing-rule.fll");
  EXPECT_EQ(error_of(file), file.string() +
                                ": rule base incomplete: 24 rules, 25 term pairs, no rule for "
                                "(E is PB, EC is NB)");
}

TEST(FuzzyDesignErrors, MissingRuleInFisIsDetected) {
  const auto file = fixture("missing-rule.fis");
  EXPECT_EQ(error_of(file), file.string() +
                                ": rule base incomplete: 24 rules, 25 term pairs, no rule for "
                                "(E is NB, EC is NB)");
}

TEST(FuzzyDesignErrors, MissingInputVariableListsTheInputsPresent) {
  const auto file = fixture("missing-variable.fll");
  EXPECT_EQ(error_of(file), file.string() + ": missing input variable 'EC' (inputs: E, DE)");
}

TEST(FuzzyDesignErrors, TruncatedFisIsReported) {
  const auto file = fixture("truncated.fis");
  EXPECT_EQ(error_of(file), file.string() + ": missing input variable 'EC' (inputs: E)");
}

TEST(FuzzyDesignErrors, FisRuleWithOutOfRangeTermIndexIsReported) {
  const std::string msg = error_of(fixture("bad-rule-index.fis"));
  EXPECT_TRUE(contains(msg, "the code <9> refers to a term out of range from variable <EC>"))
      << msg;
}

TEST(FuzzyDesignErrors, ConflictingRulesForOnePairAreRejected) {
  std::string text = slurp(shipped("paper.fll"));
  text += "  rule: if E is ZE and EC is ZE then RF is PB\n";
  try {
    (void)Design::from_fll(text, "conflict");
    FAIL() << "conflicting rules accepted";
  } catch (const DesignError& e) {
    EXPECT_STREQ(e.what(),
                 "conflict: conflicting rules for (E is ZE, EC is ZE): RF is ZE and RF is PB");
  }
}

TEST(FuzzyDesignErrors, EmptyTextIsReportedNotCrashed) {
  EXPECT_THROW((void)Design::from_fll("", "empty.fll"), DesignError);
  EXPECT_THROW((void)Design::from_fis("", "empty.fis"), DesignError);
  EXPECT_THROW((void)Design::from_fis("[System]\nNumInputs=x\n", "junk.fis"), DesignError);
}

}  // namespace
}  // namespace fbsched::fuzzy
