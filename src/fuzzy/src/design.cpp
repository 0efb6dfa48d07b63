// SPDX-License-Identifier: Apache-2.0
#include "fbsched/fuzzy/design.hpp"

#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "fbsched/config/yaml.hpp"  // read_input_file
#include "fbsched/sched/fuzzy_table.hpp"

namespace fbsched::fuzzy {
namespace {

// fl::Exception::what() appends "{at ::fn() [line:N]}" frames that mean
// nothing to a user of a design file; keep the message only.
std::string clean(const std::string& what) {
  std::string msg = what.substr(0, what.find("\n{at"));
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  return msg;
}

// A regular file of at most 1 MiB (config::read_input_file).
std::string read_file(const std::filesystem::path& file) {
  try {
    return config::read_input_file(file, "design file");
  } catch (const config::ConfigError& e) {
    throw DesignError(e.what());
  }
}

template <class Import>
std::unique_ptr<fl::Engine> import(const std::string& source, Import&& how) {
  // fuzzylite prints unloadable rules to stdout; we report them ourselves.
  fl::fuzzylite::setLogging(false);
  try {
    return std::unique_ptr<fl::Engine>(how());
  } catch (const fl::Exception& e) {
    throw DesignError(source + ": " + clean(e.what()));
  } catch (const std::exception& e) {
    throw DesignError(source + ": " + e.what());
  }
}

// A proposition "V is T" without hedges, or null.
const fl::Proposition* plain(const fl::Expression* x) {
  if (x == nullptr || x->type() != fl::Expression::Proposition) return nullptr;
  const auto* p = static_cast<const fl::Proposition*>(x);
  if (p->variable == nullptr || p->term == nullptr || !p->hedges.empty()) return nullptr;
  return p;
}

// (E term, EC term) if the antecedent is "E is a and EC is b" in either order.
std::optional<std::pair<std::string, std::string>> cell_of(const fl::Rule& rule) {
  const fl::Expression* x = rule.getAntecedent()->getExpression();
  if (x == nullptr || x->type() != fl::Expression::Operator) return std::nullopt;
  const auto* op = static_cast<const fl::Operator*>(x);
  if (op->name != fl::Rule::andKeyword()) return std::nullopt;
  const fl::Proposition* a = plain(op->left);
  const fl::Proposition* b = plain(op->right);
  if (a == nullptr || b == nullptr) return std::nullopt;
  if (a->variable->getName() == kChangeVariable) std::swap(a, b);
  if (a->variable->getName() != kErrorVariable || b->variable->getName() != kChangeVariable)
    return std::nullopt;
  return std::pair{a->term->getName(), b->term->getName()};
}

std::string consequent_of(const fl::Rule& rule) {
  const auto& conclusions = rule.getConsequent()->conclusions();
  if (conclusions.size() != 1 || conclusions.front()->term == nullptr) return {};
  return conclusions.front()->term->getName();
}

std::string names_of(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

}  // namespace

Design::Design(std::unique_ptr<fl::Engine> engine, std::string source)
    : engine_(std::move(engine)), source_(std::move(source)) {
  bind();
}
Design::Design(Design&&) noexcept = default;
Design& Design::operator=(Design&&) noexcept = default;
Design::~Design() = default;

void Design::bind() {
  e_ = engine_->getInputVariable(std::string(kErrorVariable));
  ec_ = engine_->getInputVariable(std::string(kChangeVariable));
  rf_ = engine_->getOutputVariable(std::string(kOutputVariable));
}

Design Design::load(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".fll" && ext != ".fis")
    throw DesignError(file.string() + ": unknown design format '" + ext +
                      "' (expected .fll or .fis)");
  const std::string text = read_file(file);
  return ext == ".fll" ? from_fll(text, file.string()) : from_fis(text, file.string());
}

Design Design::from_fll(const std::string& text, const std::string& source) {
  return validated(import(source, [&] { return fl::FllImporter().fromString(text); }), source);
}

Design Design::from_fis(const std::string& text, const std::string& source) {
  return validated(import(source, [&] { return fl::FisImporter().fromString(text); }), source);
}

Design Design::paper() {
  return load(sched::data_dir() / "fuzzy" / "paper.fll");
}

Design Design::validated(std::unique_ptr<fl::Engine> engine, std::string source) {
  const auto fail = [&](const std::string& what) { throw DesignError(source + ": " + what); };
  if (!engine) fail("the importer returned no engine");

  std::vector<std::string> inputs, outputs;
  for (const auto* v : engine->inputVariables()) inputs.push_back(v->getName());
  for (const auto* v : engine->outputVariables()) outputs.push_back(v->getName());
  for (const auto name : {kErrorVariable, kChangeVariable})
    if (!engine->hasInputVariable(std::string(name)))
      fail("missing input variable '" + std::string(name) + "' (inputs: " + names_of(inputs) + ")");
  if (!engine->hasOutputVariable(std::string(kOutputVariable)))
    fail("missing output variable '" + std::string(kOutputVariable) +
         "' (outputs: " + names_of(outputs) + ")");
  for (const auto name : {kErrorVariable, kChangeVariable})
    if (engine->getInputVariable(std::string(name))->numberOfTerms() == 0)
      fail("input variable '" + std::string(name) + "' has no terms");

  std::string status;
  if (!engine->isReady(&status)) {
    std::replace(status.begin(), status.end(), '\n', ' ');
    while (!status.empty() && status.back() == ' ') status.pop_back();
    fail("engine not ready: " + status);
  }

  // A rule the importer could not parse stays in the block, unloaded; it
  // would silently never fire, so it is an error here.
  std::map<std::pair<std::string, std::string>, std::string> cells;
  std::size_t count = 0;
  for (const auto* block : engine->ruleBlocks()) {
    if (!block->isEnabled()) continue;
    for (const auto* rule : block->rules()) {
      ++count;
      if (!rule->isLoaded()) fail("rule cannot be loaded: '" + rule->getText() + "'");
      const auto cell = cell_of(*rule);
      if (!cell) continue;
      const std::string rf = consequent_of(*rule);
      const auto [it, fresh] = cells.emplace(*cell, rf);
      if (!fresh && it->second != rf)
        fail("conflicting rules for (E is " + cell->first + ", EC is " + cell->second +
             "): RF is " + it->second + " and RF is " + rf);
    }
  }
  const auto* e = engine->getInputVariable(std::string(kErrorVariable));
  const auto* ec = engine->getInputVariable(std::string(kChangeVariable));
  std::vector<std::string> missing;
  for (const auto* a : e->terms())
    for (const auto* b : ec->terms())
      if (!cells.contains({a->getName(), b->getName()}))
        missing.push_back("(E is " + a->getName() + ", EC is " + b->getName() + ")");
  if (!missing.empty())
    fail("rule base incomplete: " + std::to_string(count) + " rules, " +
         std::to_string(e->numberOfTerms() * ec->numberOfTerms()) + " term pairs, no rule for " +
         names_of(missing));

  return Design(std::move(engine), std::move(source));
}

Design Design::clone() const {
  return Design(std::unique_ptr<fl::Engine>(engine_->clone()), source_);
}

double Design::evaluate(double e, double ec) {
  const auto clamp = [](const fl::InputVariable* v, double x) {
    if (std::isnan(x)) return 0.0;
    return std::clamp(x, v->getMinimum(), v->getMaximum());
  };
  e_->setValue(clamp(e_, e));
  ec_->setValue(clamp(ec_, ec));
  engine_->process();
  return rf_->getValue();
}

std::vector<LinguisticRule> Design::rules() const {
  std::vector<LinguisticRule> out;
  for (const auto* block : engine_->ruleBlocks())
    for (const auto* rule : block->rules())
      if (const auto cell = cell_of(*rule))
        out.push_back({cell->first, cell->second, consequent_of(*rule)});
  return out;
}

namespace {
const fl::Variable* variable_of(const fl::Engine& engine, std::string_view name,
                                const std::string& source) {
  const std::string n(name);
  if (engine.hasInputVariable(n)) return engine.getInputVariable(n);
  if (engine.hasOutputVariable(n)) return engine.getOutputVariable(n);
  throw DesignError(source + ": no variable '" + n + "'");
}
}  // namespace

std::vector<std::string> Design::terms(std::string_view variable) const {
  std::vector<std::string> out;
  for (const auto* t : variable_of(*engine_, variable, source_)->terms())
    out.push_back(t->getName());
  return out;
}

double Design::membership(std::string_view variable, std::string_view term, double x) const {
  const auto* v = variable_of(*engine_, variable, source_);
  const std::string t(term);
  if (!v->hasTerm(t))
    throw DesignError(source_ + ": variable '" + v->getName() + "' has no term '" + t + "'");
  return v->getTerm(t)->membership(x);
}

std::pair<double, double> Design::range(std::string_view variable) const {
  const auto* v = variable_of(*engine_, variable, source_);
  return {v->getMinimum(), v->getMaximum()};
}

std::pair<std::string, int> Design::defuzzifier() const {
  const fl::Defuzzifier* d = rf_->getDefuzzifier();
  if (d == nullptr) return {"none", 0};
  const auto* integral = dynamic_cast<const fl::IntegralDefuzzifier*>(d);
  return {d->className(), integral != nullptr ? integral->getResolution() : 0};
}

}  // namespace fbsched::fuzzy
