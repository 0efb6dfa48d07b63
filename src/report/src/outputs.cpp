// SPDX-License-Identifier: Apache-2.0
#include "fbsched/report/outputs.hpp"

#include <openssl/evp.h>

#include <cmath>
#include <ctime>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "fbsched/report/csv.hpp"
#include "fbsched/report/file.hpp"
#include "fbsched/report/trace_files.hpp"
#include "fbsched/version.hpp"

namespace fbsched::report {

namespace {

using Json = nlohmann::ordered_json;  // members stay in the order written

// A non-finite number is null (docs/outputs.md); the summary says why with a flag.
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}
Json numbers(const std::vector<double>& v) {
  Json a = Json::array();
  for (const double x : v) a.push_back(number(x));
  return a;
}
Json text(std::string_view s) {
  return valid_utf8(s);
}
Json text_or_null(std::string_view s) {
  return s.empty() ? Json(nullptr) : text(s);
}

std::string utc(std::chrono::system_clock::time_point t) {
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
  const std::time_t s = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  (void)::gmtime_r(&s, &tm);
  char buf[40];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(buf + n, sizeof buf - n, ".%03dZ", static_cast<int>(ms % 1000));
  return buf;
}

Json results(const sim::Summary& s) {
  Json j;
  j["scenario"] = text(s.scenario);
  j["policy"] = text(s.policy);
  j["noise"] = number(s.noise);
  j["seed"] = s.seed;
  j["duration"] = number(s.duration);
  // A plant that blew up leaves an infinite or NaN error: written as null, and flagged.
  j["diverged"] = !std::isfinite(s.mean_error) || s.verdict.kind == sim::Verdict::Kind::diverged;
  // Whether the result can be trusted, and if not, when and why (docs/realtime.md).
  j["valid"] = s.verdict.valid();
  j["verdict"] = {{"kind", text(std::string(sim::to_string(s.verdict.kind)))},
                  {"at", number(s.verdict.at)},
                  {"reason", text(s.verdict.reason)},
                  {"reached", number(s.reached)}};
  j["error"] = {{"mean", number(s.mean_error)},
                {"max", number(s.max_error)},
                {"per_second", numbers(s.error_per_second)}};
  j["utilisation"] = {{"actual_per_second", numbers(s.actual_utilisation_per_second)},
                      {"measured_per_second", numbers(s.measured_utilisation_per_second)}};
  Json tasks = Json::array();
  for (const auto& t : s.tasks)
    tasks.push_back({{"name", text(t.name)},
                     {"jobs", t.jobs},
                     {"completed", t.completed},
                     {"deadline_misses", t.deadline_misses},
                     {"misses_per_second", t.misses_per_second}});
  j["tasks"] = std::move(tasks);
  j["scheduler"] = {{"invocations", s.invocations},
                    {"rejected_commands", s.rejected_commands},
                    {"unanswered_reports", s.unanswered_reports},
                    {"foreign_commands", s.foreign_commands},
                    {"fallback_invocations", s.fallback_invocations},
                    {"fallback_first", number(s.fallback_first)},
                    {"fallback_last", number(s.fallback_last)}};
  return j;
}

// The scenario file's name alone: equal runs may read it from different directories.
Json file_name(const std::string& path) {
  return path.empty() ? Json(nullptr) : text(std::filesystem::path(path).filename().string());
}

Json parameters(const config::Scenario& sc, const RunContext& ctx) {
  Json j;
  j["time_model"] = ctx.speed > 0.0 ? "realtime" : "virtual";
  j["speed"] = ctx.speed > 0.0 ? number(ctx.speed) : Json(nullptr);
  j["scheduling"] = sc.scheduling == kernel::Scheduling::edf ? "edf" : "fixed-priority";
  j["set_period"] = sc.set_period == kernel::SetPeriod::retime ? "retime" : "keep-release";
  j["exec_noise_variance"] =
      sc.tasks.empty() ? Json(nullptr) : number(sc.tasks.front().exec.noise_variance);
  j["sample_period"] = number(sc.sample_period);
  j["window"] = number(sc.window);
  const auto& p = sc.scheduler.policy;
  j["scheduler"] = {
      {"u_ref", number(p.u_ref)},
      {"period", number(sc.scheduler.period)},
      {"exec_time", number(sc.scheduler.exec_time)},
      {"priority", sc.scheduler.priority},
      {"table", p.table == "paper" ? Json("paper") : file_name(p.table)},
      {"design", file_name(p.design)},
      {"ge", number(p.ge)},
      {"gec", number(p.gec)},
      {"grf", number(p.grf)},
      {"first_ec", p.first_ec == sched::FirstEc::error ? "error" : "zero"},
  };
  Json tasks = Json::array();
  for (const auto& t : sc.tasks) {
    const bool control = t.kind == config::TaskKind::control;
    tasks.push_back({
        {"name", text(t.name)},
        {"kind", control ? "control" : "other"},
        {"loop", control && t.loop < sc.loops.size() ? text(sc.loops[t.loop].name) : Json(nullptr)},
        {"period", number(t.period)},
        {"h_max", control ? number(t.h_max) : Json(nullptr)},
        {"priority", t.priority},
    });
  }
  j["tasks"] = std::move(tasks);
  return j;
}

// Every number with a unit; "1" is dimensionless, the unlisted numbers are counts.
Json units() {
  return {
      {"noise", "1"},
      {"duration", "s"},
      {"error.mean", "m"},
      {"error.max", "m"},
      {"error.per_second", "m"},
      {"utilisation.actual_per_second", "1"},
      {"utilisation.measured_per_second", "1"},
      {"incomplete.reached", "s"},
      {"scheduler.fallback_first", "s"},
      {"scheduler.fallback_last", "s"},
      {"parameters.speed", "1"},
      {"parameters.exec_noise_variance", "1"},
      {"parameters.sample_period", "s"},
      {"parameters.window", "s"},
      {"parameters.scheduler.u_ref", "1"},
      {"parameters.scheduler.period", "s"},
      {"parameters.scheduler.exec_time", "s"},
      {"parameters.scheduler.ge", "1"},
      {"parameters.scheduler.gec", "1"},
      {"parameters.scheduler.grf", "1"},
      {"parameters.tasks.period", "s"},
      {"parameters.tasks.h_max", "s"},
  };
}

std::string absolute(const std::string& path) {
  if (path.empty()) return path;
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return ec ? std::filesystem::absolute(path).lexically_normal().string() : p.string();
}

Json provenance(const config::Scenario& sc, const RunContext& ctx) {
  Json j;
  j["fbsched_version"] = std::string(kVersion);
  j["git_commit"] = std::string(kGitCommit);
  j["vendors"] = {{"fastdds", std::string(kFastddsVersion)},
                  {"cyclonedds", std::string(kCycloneddsVersion)}};
  j["program"] = text(ctx.program);
  j["execution"] = text(ctx.execution);
  j["transport"] = ctx.vendor.empty()
                       ? Json(nullptr)
                       : Json{{"vendor", text(ctx.vendor)},
                              {"domain", ctx.domain ? Json(*ctx.domain) : Json(nullptr)}};
  j["run_id"] = text_or_null(ctx.run_id);
  const std::string source = absolute(sc.source.string());
  j["scenario_file"] = text_or_null(source);
  const std::string hash = source.empty() ? "" : file_sha256(source);
  j["scenario_sha256"] = text_or_null(hash);
  const auto& p = sc.scheduler.policy;
  j["table_file"] = p.table == "paper" ? Json(nullptr) : text_or_null(absolute(p.table));
  j["design_file"] = text_or_null(absolute(p.design));
  j["started_at"] = utc(ctx.started);
  j["written_at"] = utc(std::chrono::system_clock::now());
  return j;
}

std::string dump(const Json& j, int indent) {
  // Names are made valid UTF-8 already; `replace` is the backstop that keeps the JSON valid.
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

std::string summary_json(const sim::Summary& s) {
  return dump(results(s), 2) + "\n";
}

std::string summary_document(const sim::RunResult& r, const RunContext& context,
                             const std::optional<Incomplete>& incomplete) {
  Json j;
  j["schema_version"] = kSummarySchemaVersion;
  j["complete"] = !incomplete.has_value();
  if (incomplete)
    j["incomplete"] = {{"reason", text(incomplete->reason)},
                       {"reached", number(incomplete->reached)}};
  Json res = results(r.summary);
  for (auto& [k, v] : res.items()) j[k] = std::move(v);
  j["parameters"] = parameters(r.scenario, context);
  j["units"] = units();
  j["provenance"] = provenance(r.scenario, context);  // last: comparable_summary() cuts here
  return dump(j, 2) + "\n";
}

void write_summary(const std::filesystem::path& dir, std::string_view text) {
  const auto file = dir / "summary.json";
  try {
    write_file(dir / "summary.json.part", text);
  } catch (const OutputError& e) {
    throw OutputError(file, e.action(), e.error_number());  // the file the user knows
  }
  std::error_code ec;
  std::filesystem::rename(dir / "summary.json.part", file, ec);
  if (ec) throw OutputError(file, "cannot write", ec.value());
}

std::string_view comparable_summary(std::string_view text) {
  const auto at = text.find("\n  \"provenance\": ");
  return at == std::string_view::npos ? text : text.substr(0, at + 1);
}

std::string file_sha256(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return "";
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &n, EVP_sha256(), nullptr) != 1) return "";
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 0xF];
  }
  return hex;
}

void write_outputs(const sim::RunResult& r, const std::filesystem::path& dir,
                   const RunContext& context) {
  TraceFiles files(dir, r);
  std::vector<double> pos(r.position.size()), ref(r.reference.size());
  for (std::size_t k = 0; k < r.grid_t.size(); ++k) {
    for (std::size_t l = 0; l < pos.size(); ++l) pos[l] = r.position[l][k];
    for (std::size_t l = 0; l < ref.size(); ++l) ref[l] = r.reference[l][k];
    files.grid(r.grid_t[k], pos, ref, r.error[k]);
  }
  for (const auto& inv : r.invocations) files.invocation(inv);
  for (const auto& p : r.periods) files.period(p);
  for (const auto& w : r.windows) files.window(w);
  for (const auto& e : r.jobs) files.job(e);
  files.close();
  write_summary(dir, summary_document(r, context));
}

}  // namespace fbsched::report
