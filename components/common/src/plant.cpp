#include "fbsched/component/plant.hpp"

#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <stdexcept>

#include "fbsched/sim/plant_sim.hpp"

namespace fbsched::component {
namespace {

// One executor's plants, with the requests and actuations not yet applied.
struct Instance {
  std::unique_ptr<sim::PlantSim> sim;
  std::vector<std::deque<msg::PlantSampleRequest>> requests;              // per loop, in seq order
  std::vector<std::map<std::uint64_t, msg::ActuatorCommand>> actuations;  // per loop, by seq
  std::vector<std::uint64_t> applied;  // last actuation seq applied, per loop
  std::vector<std::size_t> published;  // grid points published, per loop
  bool actuation_probe = false;        // the executor's seq-0 actuation arrived
  bool request_probe = false;          // ... and its seq-0 request, still to answer
  bool ended = false;
};

// Publishes a plant's recorded grid points from `published` on, in blocks of
// up to kMaxTrace: full blocks only, or everything left when `all`.
transport::Status publish_trace_blocks(transport::Writer<msg::PlantTrace>& trace,
                                       std::uint32_t executor_id, const sim::PlantSim& sim,
                                       std::vector<std::size_t>& published, bool all) {
  msg::PlantTrace block;
  block.executor_id = executor_id;
  block.grid_period = kernel::to_seconds(sim.grid_period());
  for (std::size_t l = 0; l < sim.loops(); ++l) {
    const auto& rec = sim.recorded(l);
    while (published[l] < rec.size() && (all || rec.size() - published[l] >= msg::kMaxTrace)) {
      const std::size_t n = std::min(msg::kMaxTrace, rec.size() - published[l]);
      block.loop_id = static_cast<std::uint32_t>(l);
      block.first = published[l];
      block.outputs.assign(rec.begin() + static_cast<std::ptrdiff_t>(published[l]),
                           rec.begin() + static_cast<std::ptrdiff_t>(published[l] + n));
      if (auto st = trace.write(block); !st) return st;
      published[l] += n;
    }
  }
  return {};
}

}  // namespace

int run_plant(const PlantOptions& opt, transport::Participant& participant, const std::string& id) {
  const config::Scenario sc = opt.run.load();
  StatusReporter status(participant, id, msg::ComponentKind::plant);
  auto requests =
      participant.create_reader<msg::PlantSampleRequest>(transport::topics::plant_sample_request);
  auto actuations =
      participant.create_reader<msg::ActuatorCommand>(transport::topics::actuator_command);
  auto time = participant.create_reader<msg::TimeControl>(transport::topics::time_control);
  auto outputs = participant.create_writer<msg::PlantOutput>(transport::topics::plant_output);
  auto trace = participant.create_writer<msg::PlantTrace>(transport::topics::plant_trace);
  auto peers = participant.create_reader<msg::ComponentStatus>(transport::topics::component_status);
  status.set(msg::ComponentState::ready, 0.0, std::to_string(sc.loops.size()) + " loops");

  std::map<std::uint32_t, Instance> instances;
  const auto instance = [&](std::uint32_t e) -> Instance& {
    auto& in = instances[e];
    if (!in.sim) {
      in.sim = std::make_unique<sim::PlantSim>(sc);
      in.requests.resize(sc.loops.size());
      in.actuations.resize(sc.loops.size());
      in.applied.assign(sc.loops.size(), 0);
      in.published.assign(sc.loops.size(), 0);
    }
    return in;
  };
  const auto write = [](auto& w, const auto& m) {
    if (auto st = w.write(m); !st) throw std::runtime_error("plant output: " + st.message());
  };
  const auto publish_grid = [&](std::uint32_t e, Instance& in, bool all) {
    if (auto st = publish_trace_blocks(trace, e, *in.sim, in.published, all); !st)
      throw std::runtime_error("plant trace: " + st.message());
  };
  // Applies actuations up to `upto` on loop l, in seq order; false if one is missing.
  const auto apply_until = [&](Instance& in, std::size_t l, std::uint64_t upto) {
    auto& pending = in.actuations[l];
    while (in.applied[l] < upto) {
      const auto it = pending.find(in.applied[l] + 1);
      if (it == pending.end()) return false;
      in.sim->actuate(l, kernel::from_seconds(it->second.virtual_time),
                      it->second.u.empty() ? 0.0 : it->second.u[0]);
      in.applied[l] = it->first;
      pending.erase(it);
    }
    return true;
  };

  std::vector<transport::Sample<msg::PlantSampleRequest>> req_buf;
  std::vector<transport::Sample<msg::ActuatorCommand>> act_buf;
  std::vector<transport::Sample<msg::TimeControl>> time_buf;
  const std::int64_t started = wall_ns();
  bool any_run = false;
  double last_time = 0.0;
  while (!stop_requested()) {
    (void)requests.wait_for_data(std::chrono::milliseconds(20));
    act_buf.clear();
    actuations.take(act_buf);
    for (auto& s : act_buf) {
      if (!s.info.valid_data || s.data.loop_id >= sc.loops.size()) continue;
      if (s.data.seq == 0)
        instance(s.data.executor_id).actuation_probe = true;
      else
        instance(s.data.executor_id)
            .actuations[s.data.loop_id]
            .emplace(s.data.seq, std::move(s.data));
    }
    req_buf.clear();
    requests.take(req_buf);
    for (auto& s : req_buf) {
      if (!s.info.valid_data || s.data.loop_id >= sc.loops.size()) continue;
      if (s.data.seq == 0)
        instance(s.data.executor_id).request_probe = true;
      else
        instance(s.data.executor_id).requests[s.data.loop_id].push_back(s.data);
    }
    time_buf.clear();
    time.take(time_buf);
    for (const auto& s : time_buf) {
      if (!s.info.valid_data) continue;
      if (s.data.kind == msg::TimeControlKind::run_start) {
        instance(s.data.executor_id);
        any_run = true;
      } else if (s.data.kind == msg::TimeControlKind::run_end ||
                 s.data.kind == msg::TimeControlKind::run_abort) {
        auto& in = instance(s.data.executor_id);
        // Every actuation is in by now (the executor sent them before the end).
        for (std::size_t l = 0; l < sc.loops.size(); ++l) {
          const auto last =
              in.actuations[l].empty() ? in.applied[l] : in.actuations[l].rbegin()->first;
          (void)apply_until(in, l, last);
        }
        if (s.data.kind == msg::TimeControlKind::run_end)
          in.sim->finish(kernel::from_seconds(s.data.virtual_time));
        publish_grid(s.data.executor_id, in, true);
        in.ended = true;
        any_run = true;
      }
    }
    for (auto& [e, in] : instances) {
      // Answer the handshake once both topics have carried a probe, and once
      // the logger listens to the grid trace (it must see every point).
      if (in.request_probe && in.actuation_probe &&
          (!opt.require_logger || trace.matched_count() > 0)) {
        msg::PlantOutput m;
        m.executor_id = e;
        m.wall_ns = wall_ns();
        write(outputs, m);
        in.request_probe = false;
      }
      for (std::size_t l = 0; l < sc.loops.size(); ++l) {
        auto& q = in.requests[l];
        while (!q.empty() && apply_until(in, l, q.front().actuation_seq)) {
          const auto& r = q.front();
          msg::PlantOutput m;
          m.executor_id = e;
          m.loop_id = r.loop_id;
          m.request_seq = r.seq;
          m.virtual_time = r.virtual_time;
          m.output = {in.sim->sample(l, kernel::from_seconds(r.virtual_time))};
          m.wall_ns = wall_ns();
          write(outputs, m);
          if (last_time == 0.0) status.set(msg::ComponentState::running, r.virtual_time);
          last_time = r.virtual_time;
          q.pop_front();
        }
      }
      publish_grid(e, in, false);
    }
    status.progress(last_time);
    if (opt.exit_after_run && any_run) {
      bool all = true;
      for (const auto& [e, in] : instances) all = all && in.ended;
      if (all) break;
    }
    if (!any_run && static_cast<double>(wall_ns() - started) * 1e-9 > opt.start_timeout)
      throw std::runtime_error("no executor started a run within " +
                               std::to_string(opt.start_timeout) + " s");
  }
  // The trace must reach the logger before our writer goes. Its `stopped`
  // status proves it; waiting for acknowledgments instead could stall on a
  // logger that already left (until its participant lease expires).
  if (opt.require_logger && !stop_requested()) {
    const bool done = wait_for_logger_done(peers, std::chrono::seconds(15));
    if (!done)
      std::fprintf(stderr,
                   "fbsched-plant: warning: the logger did not confirm the end of the run\n");
  }
  status.set(msg::ComponentState::stopped, last_time);
  return 0;
}

}  // namespace fbsched::component

namespace fbsched::component {

int run_realtime_plant(const PlantOptions& opt, transport::Participant& participant,
                       const std::string& id) {
  const config::Scenario sc = opt.run.load();
  StatusReporter status(participant, id, msg::ComponentKind::plant);
  auto actuations =
      participant.create_reader<msg::ActuatorCommand>(transport::topics::actuator_command);
  auto time = participant.create_reader<msg::TimeControl>(transport::topics::time_control);
  auto outputs = participant.create_writer<msg::PlantOutput>(transport::topics::plant_output,
                                                             participant.qos().profile(opt.qos));
  auto trace = participant.create_writer<msg::PlantTrace>(transport::topics::plant_trace);
  auto peers = participant.create_reader<msg::ComponentStatus>(transport::topics::component_status);
  status.set(msg::ComponentState::ready, 0.0,
             "real time, " + std::to_string(opt.rate) + " Hz, QoS " + opt.qos);

  // One executor in real time: its run start fixes the shared clock.
  std::optional<msg::TimeControl> start;
  std::vector<transport::Sample<msg::TimeControl>> tbuf;
  const std::int64_t t0 = wall_ns();
  while (!start && !stop_requested()) {
    (void)time.wait_for_data(std::chrono::milliseconds(20));
    tbuf.clear();
    time.take(tbuf);
    for (const auto& s : tbuf)
      if (s.info.valid_data && s.data.kind == msg::TimeControlKind::run_start) start = s.data;
    if (static_cast<double>(wall_ns() - t0) * 1e-9 > opt.start_timeout)
      throw std::runtime_error("no executor started a run within " +
                               std::to_string(opt.start_timeout) + " s");
  }
  if (!start) return 130;
  double speed = 1.0;
  if (const auto at = start->message.find("speed="); at != std::string::npos)
    speed = std::stod(start->message.substr(at + 6));
  const std::uint32_t e = start->executor_id;
  sim::PlantSim sim(sc);
  std::vector<kernel::Time> now_at(sc.loops.size(), 0);
  std::vector<std::size_t> published(sc.loops.size(), 0);
  std::map<std::uint64_t, msg::ActuatorCommand> pending;
  std::vector<std::uint64_t> applied(sc.loops.size(), 0);
  std::vector<transport::Sample<msg::ActuatorCommand>> abuf;
  // The run goes on if a write fails; the block is tried again at the next step.
  const auto flush_grid = [&](bool all) {
    (void)publish_trace_blocks(trace, e, sim, published, all);
  };
  status.set(msg::ComponentState::running, 0.0);
  const kernel::Time end = kernel::from_seconds(sc.duration);
  bool ended = false;
  for (std::int64_t k = 1; !stop_requested() && !ended; ++k) {
    const std::int64_t due =
        start->wall_ns + static_cast<std::int64_t>(static_cast<double>(k) * 1e9 / opt.rate);
    while (wall_ns() < due && !stop_requested())
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    const kernel::Time v = std::min(
        end, static_cast<kernel::Time>(static_cast<double>(wall_ns() - start->wall_ns) * speed));
    // Actuations take effect at their own virtual time, or now if that has passed.
    abuf.clear();
    actuations.take(abuf);
    for (auto& s : abuf)
      if (s.info.valid_data && s.data.executor_id == e && s.data.loop_id < sc.loops.size())
        pending.emplace((static_cast<std::uint64_t>(s.data.loop_id) << 48) | s.data.seq,
                        std::move(s.data));
    for (auto it = pending.begin(); it != pending.end();) {
      const auto l = it->second.loop_id;
      const kernel::Time at =
          std::max(now_at[l], std::min(v, kernel::from_seconds(it->second.virtual_time)));
      sim.actuate(l, at, it->second.u.empty() ? 0.0 : it->second.u[0]);
      now_at[l] = at;
      applied[l] = it->second.seq;
      it = pending.erase(it);
    }
    for (std::size_t l = 0; l < sc.loops.size(); ++l) {
      msg::PlantOutput m;
      m.executor_id = e;
      m.loop_id = static_cast<std::uint32_t>(l);
      m.virtual_time = kernel::to_seconds(std::max(v, now_at[l]));
      m.output = {sim.sample(l, std::max(v, now_at[l]))};
      m.state = sim.state(l);  // lets the executor predict to its sampling instant
      now_at[l] = std::max(v, now_at[l]);
      m.wall_ns = wall_ns();
      (void)outputs.write(m);
    }
    flush_grid(false);
    status.progress(kernel::to_seconds(v));
    tbuf.clear();
    time.take(tbuf);
    for (const auto& s : tbuf)
      if (s.info.valid_data && (s.data.kind == msg::TimeControlKind::run_end ||
                                s.data.kind == msg::TimeControlKind::run_abort))
        ended = true;
  }
  sim.finish(end);
  flush_grid(true);
  if (opt.require_logger && !stop_requested() &&
      !wait_for_logger_done(peers, std::chrono::seconds(15)))
    std::fprintf(stderr, "fbsched-plant: warning: the logger did not confirm the end of the run\n");
  status.set(msg::ComponentState::stopped, sc.duration);
  return 0;
}

}  // namespace fbsched::component
