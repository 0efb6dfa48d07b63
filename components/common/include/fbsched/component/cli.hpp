// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one command-line layer of every fbsched executable, over CLI11: options
// declared with a description (so --help describes each), `--opt value` and
// `--opt=value`, read back with typed getters that name the option in their
// errors, one-line usage errors, and the exit codes of docs/cli.md.
// CLI11 stays out of this header, so mains do not pay for compiling it.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace fbsched::component {

/// The exit codes of every fbsched executable (docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,        ///< the command did what was asked
  kExitFailed = 1,    ///< the run failed (an error in the run, a bad file's content, a timeout)
  kExitUsage = 2,     ///< bad command line, or (launcher) a bad deployment or scenario
  kExitDegraded = 3,  ///< the run completed, but its result is degraded (summary "valid": false)
  kExitDiverged = 4,  ///< the run stopped tracking and ended early (summary "valid": false)
  kExitInterrupted = 130  ///< stopped by SIGINT or SIGTERM before the end
};

/// A usage error: reported on one line, exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A command (a program, or one of its subcommands) and its options.
class Cli {
 public:
  /// A program: it answers -h/--help and --version (fbsched::version_text(program)).
  Cli(const std::string& program, const std::string& description);
  ~Cli();
  Cli(Cli&&) noexcept;
  Cli& operator=(Cli&&) noexcept;
  Cli(const Cli&) = delete;
  Cli& operator=(const Cli&) = delete;

  /// A subcommand, e.g. `fbsched simulate`; it lives as long as this Cli.
  [[nodiscard]] Cli subcommand(const std::string& name, const std::string& description);
  /// The program then needs exactly one subcommand.
  void require_subcommand();

  /// `--name METAVAR`, described by `help`; given twice, the last one wins.
  Cli& option(const std::string& name, const std::string& metavar, const std::string& help);
  /// Like option(), but it must be given.
  Cli& required(const std::string& name, const std::string& metavar, const std::string& help);
  /// `--name METAVAR` that may be given many times (all()).
  Cli& repeatable(const std::string& name, const std::string& metavar, const std::string& help);
  /// `--name` without a value.
  Cli& flag(const std::string& name, const std::string& help);
  /// A required positional argument, read back with get(name).
  Cli& positional(const std::string& name, const std::string& help);
  /// Text after the options in --help.
  Cli& footer(const std::string& text);

  /// Parses `args` (without the program name). Returns the exit code to stop
  /// with: 0 after --help (on `out`) or --version, 2 after a usage error (one
  /// line on `err`); or nullopt to go on.
  [[nodiscard]] std::optional<int> parse(const std::vector<std::string>& args, std::ostream& out,
                                         std::ostream& err);

  /// After parse(): whether this subcommand was chosen.
  [[nodiscard]] bool chosen() const;
  /// "fbsched", or "fbsched simulate" for a subcommand, or the chosen
  /// subcommand's full name when called on the program after parse().
  [[nodiscard]] std::string name() const;

  [[nodiscard]] std::optional<std::string> get(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> all(const std::string& name) const;
  [[nodiscard]] bool has(const std::string& name) const;
  /// The option as a finite number in [lo, hi], if given. Throws UsageError.
  [[nodiscard]] std::optional<double> number(const std::string& name, double lo, double hi) const;
  /// The option as an unsigned integer <= max, if given. Throws UsageError.
  [[nodiscard]] std::optional<std::uint64_t> uint(const std::string& name,
                                                  std::uint64_t max = UINT64_MAX) const;

 private:
  Cli(std::shared_ptr<CLI::App> root, CLI::App* app);
  CLI::Option& declared(const std::string& name) const;
  std::shared_ptr<CLI::App> root_;
  CLI::App* app_;
  std::map<std::string, CLI::Option*> options_;
};

/// A whole main: parses argv into `cli`, then runs `body`. A UsageError is a
/// one-line message and exit 2; any other exception a one-line message and 1.
int run(Cli& cli, int argc, char** argv, const std::function<int()>& body);

/// Parses a finite number in [lo, hi]; `what` names it in the UsageError.
double parse_number(const std::string& what, const std::string& text, double lo, double hi);
/// Parses an unsigned integer <= max; `what` names it in the UsageError.
std::uint64_t parse_uint(const std::string& what, const std::string& text,
                         std::uint64_t max = UINT64_MAX);
/// Splits "a,b,c".
std::vector<std::string> split_list(const std::string& s);

}  // namespace fbsched::component
