#include "fbsched/component/dds_ports.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "fbsched/component/runtime.hpp"

namespace fbsched::component {

using namespace std::chrono;

namespace {
// How long a report waits for an answer while the scheduler is believed lost [s].
constexpr double kProbeWait = 0.02;

// The writer keeps only the latest command per executor (for late joiners),
// but the reader keeps many: a burst of bogus commands from another writer
// on the same instance must not overwrite the real one before it is read.
transport::QosProfile command_reader_qos(const transport::Participant& p) {
  transport::QosProfile q = p.qos().for_topic(transport::topics::period_command);
  q.depth = std::max(q.depth, 64);
  return q;
}
}  // namespace

DdsPlantPort::DdsPlantPort(transport::Participant& p, std::uint32_t executor_id, double timeout_s)
    : id_(executor_id),
      timeout_s_(timeout_s),
      requests_(p.create_writer<msg::PlantSampleRequest>(transport::topics::plant_sample_request)),
      actuations_(p.create_writer<msg::ActuatorCommand>(transport::topics::actuator_command)),
      outputs_(p.create_reader<msg::PlantOutput>(transport::topics::plant_output)) {}

bool DdsPlantPort::connected() const {
  return requests_.matched_count() > 0 && actuations_.matched_count() > 0 &&
         outputs_.matched_count() > 0;
}

bool DdsPlantPort::handshake(double timeout_s) {
  const auto until = steady_clock::now() + duration<double>(timeout_s);
  msg::PlantSampleRequest probe;
  probe.executor_id = id_;
  msg::ActuatorCommand act;
  act.executor_id = id_;
  while (steady_clock::now() < until && !stop_requested()) {
    (void)actuations_.write(act);
    (void)requests_.write(probe);
    const auto next = steady_clock::now() + milliseconds(50);
    while (steady_clock::now() < next) {
      (void)outputs_.wait_for_data(milliseconds(10));
      buf_.clear();
      outputs_.take(buf_);
      for (const auto& s : buf_)
        if (s.info.valid_data && s.data.executor_id == id_ && s.data.request_seq == 0) return true;
    }
  }
  return false;
}

double DdsPlantPort::sample(std::size_t loop, sim::Time t) {
  if (loop >= request_seq_.size()) {
    request_seq_.resize(loop + 1, 0);
    actuation_seq_.resize(loop + 1, 0);
  }
  msg::PlantSampleRequest req;
  req.executor_id = id_;
  req.loop_id = static_cast<std::uint32_t>(loop);
  req.seq = ++request_seq_[loop];
  req.virtual_time = kernel::to_seconds(t);
  req.actuation_seq = actuation_seq_[loop];
  if (auto st = requests_.write(req); !st)
    throw std::runtime_error("plant request: " + st.message());
  ++round_trips_;
  const auto until = steady_clock::now() + duration<double>(timeout_s_);
  while (true) {
    buf_.clear();
    outputs_.take(buf_);
    for (const auto& s : buf_)
      if (s.info.valid_data && s.data.executor_id == id_ && s.data.loop_id == req.loop_id &&
          s.data.request_seq == req.seq) {
        if (s.data.output.empty()) throw std::runtime_error("plant answered with no output");
        return s.data.output[0];
      }
    const auto left = until - steady_clock::now();
    if (left <= nanoseconds(0) || stop_requested())
      throw std::runtime_error("the plant did not answer sample " + std::to_string(req.seq) +
                               " of loop " + std::to_string(loop) + " within " +
                               std::to_string(timeout_s_) + " s");
    (void)outputs_.wait_for_data(
        std::min<nanoseconds>(duration_cast<nanoseconds>(left), milliseconds(50)));
  }
}

void DdsPlantPort::actuate(std::size_t loop, sim::Time t, double u) {
  if (loop >= actuation_seq_.size()) {
    request_seq_.resize(loop + 1, 0);
    actuation_seq_.resize(loop + 1, 0);
  }
  msg::ActuatorCommand a;
  a.executor_id = id_;
  a.loop_id = static_cast<std::uint32_t>(loop);
  a.seq = ++actuation_seq_[loop];
  a.virtual_time = kernel::to_seconds(t);
  a.u = {u};
  a.wall_ns = wall_ns();
  if (auto st = actuations_.write(a); !st) throw std::runtime_error("actuation: " + st.message());
}

DdsSchedulerPort::DdsSchedulerPort(transport::Participant& p, std::uint32_t executor_id,
                                   double timeout_s, bool send_truth)
    : id_(executor_id),
      timeout_s_(timeout_s),
      send_truth_(send_truth),
      reports_(p.create_writer<msg::UtilisationReport>(transport::topics::utilisation_report)),
      commands_(p.create_reader<msg::PeriodCommand>(
          transport::topics::period_command, command_reader_qos(p),
          {.on_event = [this](const transport::StatusEvent& e) {
            // Middleware hints only: a valid answer always proves a scheduler is there.
            if (e.kind == transport::EventKind::liveliness_changed)
              lost_ = e.alive_count == 0;
            else if (e.kind == transport::EventKind::unmatched && e.current_count == 0)
              lost_ = true;
            else if (e.kind == transport::EventKind::matched)
              lost_ = false;
          }})) {
  if (send_truth_)
    truth_.emplace(
        p.create_writer<msg::TrueExecutionTimes>(transport::topics::true_execution_times));
}

bool DdsSchedulerPort::connected() const {
  return reports_.matched_count() > 0 && commands_.matched_count() > 0 &&
         (!truth_ || truth_->matched_count() > 0);
}

bool DdsSchedulerPort::alive() const {
  return commands_.matched_count() > 0 && !lost_;
}

bool DdsSchedulerPort::degraded_changed() {
  const bool a = alive();
  const bool changed = a != was_alive_;
  was_alive_ = a;
  return changed;
}

msg::UtilisationReport report_message(std::uint32_t executor_id, const sim::Report& r) {
  msg::UtilisationReport rep;
  rep.executor_id = executor_id;
  rep.seq = r.seq + 1;
  rep.virtual_time = kernel::to_seconds(r.t);
  rep.measured_utilisation = r.measured_utilisation;
  rep.periods = r.periods;
  rep.wall_ns = wall_ns();
  return rep;
}

msg::TrueExecutionTimes truth_message(std::uint32_t executor_id, const sim::Report& r) {
  return {executor_id, r.seq + 1, kernel::to_seconds(r.t), r.truth.control_exec,
          r.truth.others_utilisation};
}

bool DdsSchedulerPort::handshake(double timeout_s) {
  const auto until = steady_clock::now() + duration<double>(timeout_s);
  msg::UtilisationReport probe;
  probe.executor_id = id_;
  while (steady_clock::now() < until && !stop_requested()) {
    probe.wall_ns = wall_ns();
    (void)reports_.write(probe);
    const auto next = steady_clock::now() + milliseconds(50);
    while (steady_clock::now() < next) {
      (void)commands_.wait_for_data(milliseconds(10));
      buf_.clear();
      commands_.take(buf_);
      for (const auto& s : buf_)
        if (s.info.valid_data && s.data.executor_id == id_ && s.data.seq == 0) return true;
    }
  }
  return false;
}

std::optional<sim::Command> DdsSchedulerPort::decide(const sim::Report& r) {
  // Wire sequence numbers start at 1 (report_message adds it); the executor counts from 0.
  if (truth_) {
    if (auto st = truth_->write(truth_message(id_, r)); !st)
      throw std::runtime_error("true execution times: " + st.message());
  }
  if (auto st = reports_.write(report_message(id_, r)); !st)
    throw std::runtime_error("utilisation report: " + st.message());
  ++round_trips_;

  // A scheduler known to be gone costs only a short probe wait, in which a
  // returning one is noticed by its answer.
  const bool waiting = alive();
  const double wait_s = waiting ? timeout_s_ : std::min(timeout_s_, kProbeWait);
  const auto until = steady_clock::now() + duration<double>(wait_s);
  std::optional<sim::Command> answer;
  while (true) {
    buf_.clear();
    commands_.take(buf_);
    // Judge every sample taken, so none goes uncounted: the first valid one
    // is the answer, any other is refused (a second valid one is a duplicate).
    for (const auto& s : buf_) {
      if (!s.info.valid_data) continue;
      const auto& c = s.data;
      if (c.seq == 0 && c.executor_id == id_) continue;  // a late answer to a start-up probe
      if (c.executor_id != id_) {
        // Addressed to another executor: never applied, counted and logged.
        if (executor_) executor_->count_foreign();
        std::fprintf(stderr,
                     "fbsched-executor: ignored a command for executor %u (this is executor %u)\n",
                     c.executor_id, id_);
        continue;
      }
      sim::Command cmd{c.seq == 0 ? UINT64_MAX : c.seq - 1, c.periods};
      auto why = executor_ ? executor_->validate(cmd, r.seq) : std::nullopt;
      if (!why && !answer) {
        answer = std::move(cmd);
        continue;
      }
      if (!why) why = "duplicate command for report " + std::to_string(r.seq);
      if (executor_) executor_->count_rejected();
      std::fprintf(stderr, "fbsched-executor: rejected a command (seq %llu): %s\n",
                   static_cast<unsigned long long>(c.seq), why->c_str());
    }
    if (answer) {
      lost_ = false;
      return answer;
    }
    const auto left = until - steady_clock::now();
    if (left <= nanoseconds(0) || stop_requested()) return std::nullopt;
    if (!alive() && waiting) return std::nullopt;  // lost while we waited
    (void)commands_.wait_for_data(
        std::min<nanoseconds>(duration_cast<nanoseconds>(left), milliseconds(20)));
  }
}

}  // namespace fbsched::component
