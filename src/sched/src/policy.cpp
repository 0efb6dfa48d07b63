// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <limits>

#include "fbsched/sched/policies.hpp"

namespace fbsched::sched {

void OpenLoopPolicy::decide(const Observation& obs, std::span<double> next) noexcept {
  std::copy(obs.periods.begin(), obs.periods.end(), next.begin());
}

double IdealPolicy::rescale(const Observation& obs) noexcept {
  if (obs.truth == nullptr) return 1.0;
  double control = 0.0;
  const std::size_t n = std::min(obs.periods.size(), obs.truth->control_exec.size());
  for (std::size_t i = 0; i < n; ++i) control += obs.truth->control_exec[i] / obs.periods[i];
  const double room = spec().u_ref - obs.truth->others_utilisation;
  // No room for control tasks at all: stretch every period to its maximum.
  if (!(room > 0.0)) return std::numeric_limits<double>::infinity();
  return control / room;
}

FuzzyTablePolicy::FuzzyTablePolicy(PolicySpec spec, LookupTable table)
    : RescalingPolicy(std::move(spec)), table_(table) {}

double FuzzyTablePolicy::rescale(const Observation& obs) noexcept {
  const double e = spec().u_ref - obs.measured_utilisation;
  const double ec = error_change(spec(), e, has_prev_, prev_e_);
  prev_e_ = e;
  has_prev_ = true;
  const int qe = quantise(e, spec().ge, kInputLevels);
  const int qec = quantise(ec, spec().gec, kInputLevels);
  return 1.0 + spec().grf * table_.at(qe, qec);
}

LookupTable load_table(const PolicySpec& spec) {
  if (spec.table.empty() || spec.table == "paper") return LookupTable::paper();
  return LookupTable::load(spec.table);
}

PolicyRegistry PolicyRegistry::builtin() {
  PolicyRegistry r;
  r.add("open", [](const PolicySpec&) { return std::make_unique<OpenLoopPolicy>(); });
  r.add("ideal", [](const PolicySpec& s) { return std::make_unique<IdealPolicy>(s); });
  r.add("ffs",
        [](const PolicySpec& s) { return std::make_unique<FuzzyTablePolicy>(s, load_table(s)); });
  return r;
}

void PolicyRegistry::add(std::string name, PolicyFactory factory) {
  factories_[std::move(name)] = std::move(factory);
}

bool PolicyRegistry::contains(std::string_view name) const {
  return factories_.find(name) != factories_.end();
}

std::vector<std::string> PolicyRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, _] : factories_) out.push_back(name);
  return out;
}

std::unique_ptr<Policy> PolicyRegistry::create(const PolicySpec& spec) const {
  const auto it = factories_.find(spec.name);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& [name, _] : factories_) known += (known.empty() ? "" : ", ") + name;
    throw PolicyError("unknown policy '" + spec.name + "' (known: " + known + ")");
  }
  if (!(spec.u_ref > 0.0 && spec.u_ref <= 1.0))
    throw PolicyError("policy u_ref must lie in (0, 1], got " + std::to_string(spec.u_ref));
  return it->second(spec);
}

}  // namespace fbsched::sched
