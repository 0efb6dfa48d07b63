// SPDX-License-Identifier: Apache-2.0
#pragma once
// A fuzzy scheduler design: a validated Mamdani controller loaded from FLL or FIS.
//
// The design works on the paper's quantised universes: inputs E and EC on
// -6..6 and output RF on -7..7, so eta = 1 + GRF * RF. fuzzylite does the
// inference; this wrapper turns its exceptions into DesignError and checks
// that the design is one the scheduler can use.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fl {
class Engine;
class InputVariable;
class OutputVariable;
}  // namespace fl

namespace fbsched::fuzzy {

/// Names of the variables every design must have.
inline constexpr std::string_view kErrorVariable = "E";
inline constexpr std::string_view kChangeVariable = "EC";
inline constexpr std::string_view kOutputVariable = "RF";

/// Any problem with a design. what() starts with the file (or source) name.
class DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One rule of the design in linguistic form, "if E is e and EC is ec then RF is rf".
struct LinguisticRule {
  std::string e;
  std::string ec;
  std::string rf;
};

/// A loaded design. Not thread-safe: evaluate() runs fuzzylite, which keeps
/// its state in the engine. clone() gives an independent copy.
class Design {
 public:
  /// Reads an FLL (.fll) or MATLAB (.fis) file, chosen by extension, and validates it.
  /// Throws DesignError: unreadable file, syntax error, missing variable, unloadable
  /// rule, or a rule base that leaves some (E, EC) term pair without a rule.
  static Design load(const std::filesystem::path& file);
  /// Parses FLL text; `source` names it in errors.
  static Design from_fll(const std::string& text, const std::string& source);
  /// Parses MATLAB FIS text; `source` names it in errors.
  static Design from_fis(const std::string& text, const std::string& source);
  /// The shipped reconstruction of the paper's design (data/fuzzy/paper.fll).
  static Design paper();

  Design(Design&&) noexcept;
  Design& operator=(Design&&) noexcept;
  ~Design();

  [[nodiscard]] Design clone() const;

  /// Raw (unrounded) centroid of RF for quantised-universe inputs e, ec. Inputs
  /// outside the input range saturate at its ends; NaN is read as 0.
  /// Returns NaN only if no rule fires. Does not allocate from our side; fuzzylite
  /// allocates inside process().
  [[nodiscard]] double evaluate(double e, double ec);

  /// File or source name the design came from.
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// The rules as (E term, EC term, RF term), in rule-block order.
  [[nodiscard]] std::vector<LinguisticRule> rules() const;
  /// Term names of variable E, EC or RF, in declaration order.
  [[nodiscard]] std::vector<std::string> terms(std::string_view variable) const;
  /// Membership of x in a term; throws DesignError for an unknown variable or term.
  [[nodiscard]] double membership(std::string_view variable, std::string_view term, double x) const;
  /// [min, max] of a variable's universe.
  [[nodiscard]] std::pair<double, double> range(std::string_view variable) const;
  /// fuzzylite class name and resolution of the defuzzifier, e.g. ("Centroid", 1000).
  [[nodiscard]] std::pair<std::string, int> defuzzifier() const;

 private:
  Design(std::unique_ptr<fl::Engine> engine, std::string source);
  static Design validated(std::unique_ptr<fl::Engine> engine, std::string source);
  void bind();

  std::unique_ptr<fl::Engine> engine_;
  std::string source_;
  fl::InputVariable* e_ = nullptr;
  fl::InputVariable* ec_ = nullptr;
  fl::OutputVariable* rf_ = nullptr;
};

}  // namespace fbsched::fuzzy
