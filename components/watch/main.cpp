// SPDX-License-Identifier: Apache-2.0
// fbsched-watch: the whole run's status, on any host of a multi-host deployment
// (docs/multi-host.md). It reads every component's status (transient-local, so it sees
// the states published before it joined), prints one `@status` line whenever one
// changes, and exits when the run is over: 0 once every expected component (--expect)
// has stopped, 1 as soon as one has failed. fbsched-launch --host adds it to every host.
#include "fbsched/component/main.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/node/status.hpp"
#include "fbsched/transport/topics.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) {
  g_stop = true;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');)
    if (!w.empty()) out.push_back(w);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fbsched;
  auto cli = component::component_cli(
      "fbsched-watch",
      "Shows the status of every component of a run, on whichever host it runs, and exits when "
      "the run is over (docs/multi-host.md).");
  cli.option("--expect", "NAMES",
             "comma-separated component ids the run consists of; exit 0 once all have stopped")
      .option("--timeout", "S", "give up after S wall seconds (exit 1; default: none)");
  return component::guarded_main(cli, argc, argv, [&] {
    std::signal(SIGTERM, on_stop);
    std::signal(SIGINT, on_stop);
    const auto expect = split(cli.get("--expect").value_or(""));
    const double timeout = std::stod(cli.get("--timeout").value_or("0"));
    auto participant = component::make_participant(cli, cli.get("--id").value_or("watch"));
    auto reader =
        participant.create_reader<msg::ComponentStatus>(transport::topics::component_status);
    std::map<std::string, msg::ComponentStatus> latest;
    std::vector<transport::Sample<msg::ComponentStatus>> buf;
    const auto t0 = std::chrono::steady_clock::now();
    std::printf("@status running 0 watching %zu components\n", expect.size());
    std::fflush(stdout);
    while (!g_stop) {
      buf.clear();
      reader.take(buf);
      bool changed = false;
      for (auto& s : buf) {
        if (!s.info.valid_data) continue;
        auto& slot = latest[s.data.component_id];
        changed = changed || slot.state != s.data.state || slot.message != s.data.message ||
                  slot.component_id.empty();
        slot = s.data;
      }
      std::size_t stopped = 0;
      std::string failed;
      double vt = 0.0;
      for (const auto& name : expect) {
        const auto it = latest.find(name);
        if (it == latest.end()) continue;
        if (it->second.state == msg::ComponentState::stopped) ++stopped;
        if (it->second.state == msg::ComponentState::failed && failed.empty())
          failed = name + ": " + it->second.message;
        vt = std::max(vt, it->second.virtual_time);
      }
      if (changed) {
        std::string line;
        for (const auto& [id, st] : latest) {
          char t[32];
          std::snprintf(t, sizeof t, "%.2f", st.virtual_time);
          line += (line.empty() ? "" : ", ") + id + " " + node::to_string(st.state) + " " + t;
        }
        std::printf("@status running %.3f %s\n", vt, line.c_str());
        std::fflush(stdout);
      }
      if (!failed.empty()) {
        std::printf("@status failed %.3f %s\n", vt, failed.c_str());
        std::fprintf(stderr, "fbsched-watch: component %s\n", failed.c_str());
        return component::kExitFailed;
      }
      if (!expect.empty() && stopped == expect.size()) {
        std::printf("@status stopped %.3f all %zu components stopped\n", vt, stopped);
        return component::kExitOk;
      }
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (timeout > 0 && waited > timeout) {
        std::fprintf(stderr, "fbsched-watch: the run did not end within %g s\n", timeout);
        return component::kExitFailed;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::printf("@status stopped 0 stopped by signal\n");
    return component::kExitOk;
  });
}
