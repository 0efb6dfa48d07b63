// SPDX-License-Identifier: Apache-2.0
#include "fbsched/component/cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>

#include "fbsched/version.hpp"

namespace fbsched::component {
namespace {

constexpr const char* kExitFooter =
    "Exit status: 0 success, 1 the run failed, 2 bad usage, 130 interrupted (docs/cli.md).";

std::string full_name(const CLI::App* app) {
  std::string out = app->get_name();
  for (const CLI::App* p = app->get_parent(); p != nullptr; p = p->get_parent())
    out = p->get_name() + " " + out;
  return out;
}

// The deepest subcommand chosen on the command line (or `app` itself).
const CLI::App* chosen_leaf(const CLI::App* app) {
  while (true) {
    const auto subs = app->get_subcommands();
    if (subs.empty()) return app;
    app = subs.front();
  }
}

// CLI11's messages, on one line ("The following argument was not expected: --x").
std::string one_line(std::string what) {
  std::replace(what.begin(), what.end(), '\n', ' ');
  while (!what.empty() && what.back() == ' ') what.pop_back();
  return what;
}

}  // namespace

Cli::Cli(const std::string& program, const std::string& description)
    : root_(std::make_shared<CLI::App>(description, program)), app_(root_.get()) {
  app_->add_flag_callback(
      "--version",
      [program] {
        std::cout << fbsched::version_text(program);
        throw CLI::Success();
      },
      "print the version, the git commit and both DDS vendors' versions, then exit");
  app_->footer(kExitFooter);
}

Cli::Cli(std::shared_ptr<CLI::App> root, CLI::App* app) : root_(std::move(root)), app_(app) {}
Cli::~Cli() = default;
Cli::Cli(Cli&&) noexcept = default;
Cli& Cli::operator=(Cli&&) noexcept = default;

Cli Cli::subcommand(const std::string& name, const std::string& description) {
  CLI::App* sub = app_->add_subcommand(name, description);
  sub->footer(kExitFooter);
  return Cli(root_, sub);
}

void Cli::require_subcommand() {
  app_->require_subcommand(1);
}

Cli& Cli::option(const std::string& name, const std::string& metavar, const std::string& help) {
  CLI::Option* o = app_->add_option(name, CLI::callback_t{}, help);
  o->type_name(metavar)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  options_[name] = o;
  return *this;
}

Cli& Cli::required(const std::string& name, const std::string& metavar, const std::string& help) {
  option(name, metavar, help);
  options_[name]->required();
  return *this;
}

Cli& Cli::repeatable(const std::string& name, const std::string& metavar, const std::string& help) {
  CLI::Option* o = app_->add_option(name, CLI::callback_t{}, help);
  o->type_name(metavar)->type_size(1)->expected(1)->multi_option_policy(
      CLI::MultiOptionPolicy::TakeAll);
  options_[name] = o;
  return *this;
}

Cli& Cli::flag(const std::string& name, const std::string& help) {
  options_[name] = app_->add_flag(name, help);
  return *this;
}

Cli& Cli::positional(const std::string& name, const std::string& help) {
  CLI::Option* o = app_->add_option(name, CLI::callback_t{}, help);
  o->type_name("")->required();
  options_[name] = o;
  return *this;
}

Cli& Cli::footer(const std::string& text) {
  app_->footer(text + "\n" + kExitFooter);
  return *this;
}

std::optional<int> Cli::parse(const std::vector<std::string>& args, std::ostream& out,
                              std::ostream& err) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app_->parse(reversed);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      (void)app_->exit(e, out, err);  // prints the help of the chosen subcommand
      return kExitOk;
    }
    err << full_name(chosen_leaf(app_)) << ": " << one_line(e.what()) << " (see --help)\n";
    return kExitUsage;
  }
}

bool Cli::chosen() const {
  return app_->parsed();
}

std::string Cli::name() const {
  return full_name(chosen_leaf(app_));
}

CLI::Option& Cli::declared(const std::string& name) const {
  const auto it = options_.find(name);
  if (it == options_.end()) throw std::logic_error("option " + name + " was not declared");
  return *it->second;
}

std::optional<std::string> Cli::get(const std::string& name) const {
  const CLI::Option& o = declared(name);
  if (o.count() == 0 || o.results().empty()) return std::nullopt;
  return o.results().back();
}

std::vector<std::string> Cli::all(const std::string& name) const {
  const CLI::Option& o = declared(name);
  return o.count() == 0 ? std::vector<std::string>{} : o.results();
}

bool Cli::has(const std::string& name) const {
  return declared(name).count() > 0;
}

std::optional<double> Cli::number(const std::string& name, double lo, double hi) const {
  const auto v = get(name);
  if (!v) return std::nullopt;
  return parse_number(name, *v, lo, hi);
}

std::optional<std::uint64_t> Cli::uint(const std::string& name, std::uint64_t max) const {
  const auto v = get(name);
  if (!v) return std::nullopt;
  return parse_uint(name, *v, max);
}

int run(Cli& cli, int argc, char** argv, const std::function<int()>& body) {
  if (auto code = cli.parse(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr))
    return *code;
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << cli.name() << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << cli.name() << ": " << e.what() << "\n";
    return kExitFailed;
  }
}

double parse_number(const std::string& what, const std::string& text, double lo, double hi) {
  double v = 0.0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || p != text.data() + text.size() || !std::isfinite(v))
    throw UsageError(what + ": '" + text + "' is not a number");
  if (v < lo || v > hi)
    throw UsageError(what + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

std::uint64_t parse_uint(const std::string& what, const std::string& text, std::uint64_t max) {
  std::uint64_t x = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc{} || p != text.data() + text.size())
    throw UsageError(what + ": '" + text + "' is not a non-negative integer");
  if (x > max) throw UsageError(what + ": " + text + " exceeds " + std::to_string(max));
  return x;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto end = s.find(',', start);
    out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace fbsched::component
