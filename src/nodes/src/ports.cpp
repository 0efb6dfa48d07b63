// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/ports.hpp"

#include <algorithm>
#include <cstdio>

#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {
namespace {
// How long a report waits for an answer while the scheduler is believed lost [s].
constexpr double kProbeWait = 0.02;
// Probes are resent this often until answered [s].
constexpr double kProbePeriod = 0.05;

// The writer keeps only the latest command per executor (for late joiners),
// but the reader keeps many: a burst of bogus commands from another writer
// on the same instance must not overwrite the real one before it is read.
transport::QosProfile command_reader_qos(const transport::Participant& p) {
  transport::QosProfile q = p.qos().for_topic(transport::topics::period_command);
  q.depth = std::max(q.depth, 64);
  return q;
}
}  // namespace

// ---- lockstep plant ----

LockstepPlantPort::LockstepPlantPort(node::NodeContext& ctx, std::uint32_t executor_id,
                                     double timeout_s)
    : ctx_(ctx),
      id_(executor_id),
      timeout_s_(timeout_s),
      requests_(ctx.writer<msg::PlantSampleRequest>(transport::topics::plant_sample_request)),
      actuations_(ctx.writer<msg::ActuatorCommand>(transport::topics::actuator_command)),
      outputs_(ctx.reader<msg::PlantOutput>(transport::topics::plant_output)) {}

bool LockstepPlantPort::connected() const {
  return requests_.matched_count() > 0 && actuations_.matched_count() > 0 &&
         outputs_.matched_count() > 0;
}

bool LockstepPlantPort::handshake(double timeout_s) {
  msg::PlantSampleRequest probe;
  probe.executor_id = id_;
  probe.seq = wire::kProbeSeq;
  msg::ActuatorCommand act;
  act.executor_id = id_;
  act.seq = wire::kProbeSeq;
  return ctx_.retry_until(
      [&] {
        // A lost probe is what the retry is for.
        if (!actuations_.write(act) || !requests_.write(probe)) return;
      },
      [&] {
        buf_.clear();
        outputs_.take(buf_);
        return std::any_of(buf_.begin(), buf_.end(), [&](const auto& s) {
          return s.info.valid_data && s.data.executor_id == id_ &&
                 s.data.request_seq == wire::kProbeSeq;
        });
      },
      kProbePeriod, timeout_s);
}

void LockstepPlantPort::grow(std::size_t loop) {
  if (loop < request_seq_.size()) return;
  request_seq_.resize(loop + 1, 0);
  actuation_seq_.resize(loop + 1, 0);
  held_.resize(loop + 1);
}

double LockstepPlantPort::sample(std::size_t loop, sim::Time t) {
  grow(loop);
  // The loop's held actuation rides along: the plant applies it before it answers.
  const sim::SampleRequest r{
      id_,        static_cast<std::uint32_t>(loop), ++request_seq_[loop], t, actuation_seq_[loop],
      held_[loop]};
  held_[loop].reset();
  if (auto st = requests_.write(wire::to_msg(r)); !st)
    throw node::NodeError("plant request: " + st.message());
  ++round_trips_;
  std::optional<double> y;
  bool empty = false;
  const bool answered = ctx_.await(
      [&] {
        buf_.clear();
        outputs_.take(buf_);
        for (const auto& s : buf_)
          if (s.info.valid_data && s.data.executor_id == id_ && s.data.loop_id == r.loop &&
              s.data.request_seq == r.seq) {
            if (s.data.output.empty())
              empty = true;
            else
              y = s.data.output[0];
          }
        return y.has_value() || empty;
      },
      timeout_s_);
  if (empty) throw node::NodeError("plant answered with no output");
  if (!answered && ctx_.stop_requested()) throw node::Stopped();
  if (!answered)
    throw node::NodeError("the plant did not answer sample " + std::to_string(r.seq) + " of loop " +
                          std::to_string(loop) + " within " + std::to_string(timeout_s_) + " s");
  return *y;
}

void LockstepPlantPort::actuate(std::size_t loop, sim::Time t, double u) {
  grow(loop);
  // Held for the loop's next sample request; one already held (two jobs'
  // actuations with no sample between) goes on its own first.
  if (held_[loop]) send(*held_[loop]);
  held_[loop] = sim::Actuation{id_, static_cast<std::uint32_t>(loop), ++actuation_seq_[loop], t, u};
}

void LockstepPlantPort::send(const sim::Actuation& a) {
  if (auto st = actuations_.write(wire::to_msg(a, ctx_.clock().coarse_now())); !st)
    throw node::NodeError("actuation: " + st.message());
  ++actuations_sent_;
}

void LockstepPlantPort::flush() {
  for (auto& h : held_)
    if (h) {
      send(*h);
      h.reset();
    }
}

// ---- lockstep scheduler ----

LockstepSchedulerPort::LockstepSchedulerPort(node::NodeContext& ctx, std::uint32_t executor_id,
                                             double timeout_s, bool send_truth,
                                             std::vector<std::string> bound)
    : ctx_(ctx),
      id_(executor_id),
      timeout_s_(timeout_s),
      bound_(std::move(bound)),
      reports_(ctx.writer<msg::UtilisationReport>(transport::topics::utilisation_report)),
      commands_(ctx.reader<msg::PeriodCommand>(
          transport::topics::period_command, command_reader_qos(ctx.participant()),
          {.on_event = [this](const transport::StatusEvent& e) {
            // Middleware hints only: a valid answer always proves a scheduler is there.
            if (e.kind == transport::EventKind::liveliness_changed) {
              lost_ = e.alive_count == 0;
              // One writer fewer alive: the owner of our command instance may
              // have changed (issue 10), and a standby's answer taken before the
              // change was dropped by exclusive ownership.
              if (e.alive_count < alive_writers_.exchange(e.alive_count)) ++owner_changes_;
            } else if (e.kind == transport::EventKind::unmatched) {
              if (e.current_count == 0) lost_ = true;
              ++owner_changes_;
            } else if (e.kind == transport::EventKind::matched) {
              lost_ = false;
            }
          }})) {
  if (send_truth)
    truth_.emplace(ctx.writer<msg::TrueExecutionTimes>(transport::topics::true_execution_times));
}

std::int32_t LockstepPlantPort::fewest_readers() const {
  return std::min(requests_.matched_count(), actuations_.matched_count());
}

std::int32_t LockstepSchedulerPort::fewest_readers() const {
  return truth_ ? std::min(reports_.matched_count(), truth_->matched_count())
                : reports_.matched_count();
}

bool LockstepSchedulerPort::connected() const {
  return reports_.matched_count() > 0 && commands_.matched_count() > 0 &&
         (!truth_ || truth_->matched_count() > 0);
}

bool LockstepSchedulerPort::alive() const {
  return commands_.matched_count() > 0 && !lost_;
}

bool LockstepSchedulerPort::alive_changed() {
  const bool a = alive();
  const bool changed = a != was_alive_;
  was_alive_ = a;
  return changed;
}

bool LockstepSchedulerPort::handshake(double timeout_s) {
  msg::UtilisationReport probe;
  probe.executor_id = id_;
  probe.seq = wire::kProbeSeq;
  return ctx_.retry_until(
      [&] {
        probe.wall_ns = ctx_.now();
        if (!reports_.write(probe)) return;  // a lost probe is what the retry is for
      },
      [&] {
        buf_.clear();
        commands_.take(buf_);
        // From a scheduler we obey (issue 10): it has written our command instance
        // then, so with its strength it owns it before the first report.
        return std::any_of(buf_.begin(), buf_.end(), [&](const auto& s) {
          return s.info.valid_data && s.data.executor_id == id_ && s.data.seq == wire::kProbeSeq &&
                 (bound_.empty() ||
                  std::find(bound_.begin(), bound_.end(), s.data.scheduler_id) != bound_.end());
        });
      },
      kProbePeriod, timeout_s);
}

sim::Answer LockstepSchedulerPort::decide(const sim::Report& r, sim::CommandAcceptance& accept) {
  if (truth_) {
    if (auto st = truth_->write(wire::truth_msg(id_, r)); !st)
      throw node::NodeError("true execution times: " + st.message());
  }
  const msg::UtilisationReport sent = wire::to_msg(id_, r, ctx_.now());
  if (auto st = reports_.write(sent); !st)
    throw node::NodeError("utilisation report: " + st.message());
  ++round_trips_;
  std::uint32_t changes = owner_changes_.load();

  // A scheduler known to be gone costs only a short probe wait, in which a
  // returning one is noticed by its answer.
  const bool waiting = wait_through_loss_ || alive();
  sim::Answer answer;
  ctx_.await(
      [&] {
        buf_.clear();
        commands_.take(buf_);
        // Judge every sample taken, so none goes uncounted: the first valid
        // one is the answer, any other is refused (a second valid one is a duplicate).
        for (const auto& s : buf_) {
          if (!s.info.valid_data) continue;
          const auto& c = s.data;
          // The scheduler's repeat of the command already applied, for a report
          // we sent again (below): expected, harmless, not a second answer.
          if (last_accepted_ && c.seq == asked_again_ && c == *last_accepted_) continue;
          // Another bound scheduler's equal answer to the command applied (a hot
          // standby's, delivered while ownership changed hands): redundant.
          if (last_accepted_ && c.seq == last_accepted_->seq &&
              c.periods == last_accepted_->periods &&
              c.scheduler_id != last_accepted_->scheduler_id && !bound_.empty() &&
              std::find(bound_.begin(), bound_.end(), c.scheduler_id) != bound_.end()) {
            ++redundant_;
            continue;
          }
          if (c.executor_id != id_) {
            accept.count_foreign();
            std::fprintf(stderr,
                         "fbsched-executor: ignored a command for executor %u (this is executor "
                         "%u)\n",
                         c.executor_id, id_);
            continue;
          }
          const auto cmd = wire::from_msg(c);
          if (!cmd) continue;  // a late answer to a start-up probe
          std::optional<std::string> why =
              answer.command ? std::optional<std::string>("duplicate command for report " +
                                                          std::to_string(r.seq))
                             : accept.offer(*cmd, r.seq);
          if (!why) {
            answer.command = *cmd;
            last_accepted_ = c;
            continue;
          }
          if (answer.command) accept.count_rejected();
          answer.rejected = true;
          std::fprintf(stderr, "fbsched-executor: rejected a command from '%s' (seq %llu): %s\n",
                       c.scheduler_id.c_str(), static_cast<unsigned long long>(c.seq),
                       why->c_str());
        }
        // The owner changed while we waited (a primary died): ask again, with
        // the same sample, so the new owner answers now; no timeout, no fallback.
        if (!answer.command && owner_changes_.load() != changes) {
          changes = owner_changes_.load();
          (void)reports_.write(sent);  // a lost one leaves the plain timeout
          asked_again_ = sent.seq;
          if (resent_++ == 0)
            std::fprintf(stderr,
                         "fbsched-executor: a command writer was lost; report %llu sent again\n",
                         static_cast<unsigned long long>(sent.seq));
        }
        // Lost while we waited: stop waiting.
        return answer.command.has_value() || (!wait_through_loss_ && waiting && !alive());
      },
      waiting ? timeout_s_ : std::min(timeout_s_, kProbeWait));
  if (answer.command) lost_ = false;
  return answer;
}

// ---- the command desk (real time) ----

CommandDesk::CommandDesk(node::NodeContext& ctx)
    : clock_(ctx.clock()),
      started_(ctx.now()),
      reader_(
          ctx.participant().create_reader<msg::PeriodCommand>(transport::topics::period_command)),
      thread_([this] {
        while (!done_)
          if (reader_.wait_for_data(std::chrono::milliseconds(10))) drain();
      }) {}

CommandDesk::~CommandDesk() {
  done_ = true;
  thread_.join();
}

void CommandDesk::add(std::uint32_t id) {
  const std::lock_guard lock(mutex_);
  boxes_[id];
}

std::optional<msg::PeriodCommand> CommandDesk::newest(std::uint32_t id, std::uint64_t after) {
  const std::lock_guard lock(mutex_);
  auto& b = boxes_[id];
  if (b.command && b.command->seq > after) return b.command;
  return std::nullopt;
}

std::optional<std::int64_t> CommandDesk::arrival(std::uint32_t id, std::uint64_t seq) {
  const std::lock_guard lock(mutex_);
  const auto& a = boxes_[id].arrivals;
  const auto it = a.find(seq);
  return it == a.end() ? std::nullopt : std::optional(it->second);
}

std::vector<double> CommandDesk::latencies() {
  const std::lock_guard lock(mutex_);
  std::vector<double> out;
  out.swap(latencies_);
  return out;
}

// On the desk's own thread, which only takes and stamps: taking from a
// middleware listener would deadlock against a take on another thread.
void CommandDesk::drain() {
  std::vector<transport::Sample<msg::PeriodCommand>> got;
  reader_.take(got);
  if (got.empty()) return;
  const std::int64_t now = clock_.now();
  const std::lock_guard lock(mutex_);
  for (auto& s : got) {
    if (!s.info.valid_data || s.data.seq == wire::kProbeSeq) continue;
    const auto it = boxes_.find(s.data.executor_id);
    if (it == boxes_.end()) {
      ++foreign_;
      continue;
    }
    // A command answering a report sent before this process started is a
    // transient-local replay from an earlier run with the same id.
    if (s.data.report_wall_ns < started_) continue;
    if (s.data.seq <= it->second.newest_seq) continue;  // older than what we have
    it->second.newest_seq = s.data.seq;
    it->second.arrivals[s.data.seq] = now;
    if (it->second.arrivals.size() > 256) it->second.arrivals.erase(it->second.arrivals.begin());
    if (s.data.report_wall_ns > 0)
      latencies_.push_back(static_cast<double>(now - s.data.report_wall_ns) * 1e-9);
    it->second.command = std::move(s.data);
  }
}

// ---- real-time scheduler ----

RealtimeSchedulerPort::RealtimeSchedulerPort(node::Clock& clock, std::uint32_t id,
                                             transport::Writer<msg::UtilisationReport>& reports,
                                             transport::Writer<msg::TrueExecutionTimes>* truth,
                                             CommandDesk& desk, std::int64_t period_ns)
    : clock_(clock),
      id_(id),
      reports_(reports),
      truth_(truth),
      desk_(desk),
      period_ns_(period_ns) {}

sim::Answer RealtimeSchedulerPort::decide(const sim::Report& r, sim::CommandAcceptance& accept) {
  judge(clock_.now());
  auto c = desk_.newest(id_, applied_);
  if (truth_ != nullptr)
    if (auto st = truth_->write(wire::truth_msg(id_, r)); !st) ++write_errors_;
  const auto rep = wire::to_msg(id_, r, clock_.now());
  if (auto st = reports_.write(rep); !st) ++write_errors_;
  ++reports_sent_;
  sent_.emplace_back(rep.seq, rep.wall_ns);
  sim::Answer a;
  if (!c) return a;
  const auto cmd = wire::from_msg(*c);
  if (!cmd) return a;
  applied_ = c->seq;
  if (accept.offer(*cmd, r.seq))
    a.rejected = true;
  else
    a.command = *cmd;
  return a;
}

void RealtimeSchedulerPort::judge(std::int64_t now) {
  while (!sent_.empty() && now - sent_.front().second >= period_ns_) {
    const auto [seq, at] = sent_.front();
    const auto arrived = desk_.arrival(id_, seq);
    if (!arrived || *arrived - at > period_ns_) ++missed_;
    sent_.pop_front();
  }
}

// ---- real-time plant ----

RealtimePlantPort::RealtimePlantPort(node::NodeContext& ctx, std::uint32_t id,
                                     const std::vector<config::LoopSpec>& loops,
                                     const std::string& qos)
    : clock_(ctx.clock()),
      id_(id),
      outputs_(ctx.reader<msg::PlantOutput>(transport::topics::plant_output,
                                            ctx.participant().qos().profile(qos))),
      // The same profile both ways: best effort by default, so a lost actuation is
      // superseded by the next job's instead of holding the later ones back until it is
      // repaired (reliable in-order delivery under 5 % loss delayed them by up to 0.5 s,
      // a delay that destabilised the plant itself).
      actuations_(ctx.writer<msg::ActuatorCommand>(transport::topics::actuator_command,
                                                   ctx.participant().qos().profile(qos))),
      predictor_(loops),
      seq_(loops.size(), 0) {}

// A sample older than the newest one taken is dropped (best effort may
// reorder); its request_seq is the last actuation the plant had applied.
void RealtimePlantPort::take() {
  buf_.clear();
  outputs_.take(buf_);
  for (const auto& s : buf_) {
    const auto& d = s.data;
    if (!s.info.valid_data || d.executor_id != id_ || d.loop_id >= predictor_.loops() ||
        d.output.empty())
      continue;
    const auto have = predictor_.state_time(d.loop_id);
    if (have && d.virtual_time < *have) continue;
    if (!first_) first_.emplace(d.wall_ns, d.virtual_time);
    predictor_.on_state(d.loop_id, d.virtual_time, d.state.data(), d.state.size(), d.output[0],
                        d.request_seq);
  }
}

bool RealtimePlantPort::running() {
  take();
  for (std::size_t l = 0; l < predictor_.loops(); ++l)
    if (!predictor_.state_time(l)) return false;
  return true;
}

std::optional<std::int64_t> RealtimePlantPort::plant_start(double speed) const {
  if (!first_) return std::nullopt;
  return first_->first - static_cast<std::int64_t>(first_->second / speed * 1e9);
}

double RealtimePlantPort::sample(std::size_t loop, sim::Time t) {
  take();
  const double at = kernel::to_seconds(t);
  const auto from = predictor_.state_time(loop);
  const double age = from ? at - *from : std::numeric_limits<double>::infinity();
  stale_.worst = std::max(stale_.worst, age);
  if (age > max_age_ && stale_.over++ == 0) {
    stale_.first_at = at;
    stale_.first_loop = loop;
    stale_.first_age = age;
  }
  return predictor_.predict(loop, at).value_or(0.0);
}

void RealtimePlantPort::actuate(std::size_t loop, sim::Time t, double u) {
  const sim::Actuation a{id_, static_cast<std::uint32_t>(loop), ++seq_.at(loop), t, u};
  predictor_.on_actuation(loop, a.seq, kernel::to_seconds(t), u);
  // Never waits: a lost actuation is superseded by the next job's.
  if (auto st = actuations_.write(wire::to_msg(a, clock_.now())); !st) ++write_errors_;
}

bool RealtimePlantPort::connected() const {
  return outputs_.matched_count() > 0 && actuations_.matched_count() > 0;
}

}  // namespace fbsched::nodes
