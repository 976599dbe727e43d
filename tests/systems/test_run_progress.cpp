// Proves the progress report: heartbeat lines at the wall-time period with the run's figures, progress.json
// with the same fields, the state and exit status at the end, and valid JSON whenever a reader looks.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "engine/error.hpp"
#include "systems/output/run_progress.hpp"
#include "test_support.hpp"

using namespace swsph;
using swsph::test::scratch_dir;
using swsph::test::slurp;

namespace {

/// A run_progress on a hand-driven wall clock, logging into `lines`.
struct fixture {
  scratch_dir dir;
  double wall = 100;  // an arbitrary origin
  std::vector<std::string> lines;
  explicit fixture(const std::string& name) : dir(name) {}
  systems::run_progress::options options(double every, bool console = true) {
    return {dir.path.string(),
            "demo",
            2.0,
            12.0,
            every,
            console,
            false,
            [this](const std::string& l) { lines.push_back(l); },
            [this] { return wall; }};
  }
  nlohmann::json json() const { return nlohmann::json::parse(slurp(dir / "progress.json")); }
};

}  // namespace

TEST_CASE("run_progress: a heartbeat every period of wall time, with the run's figures") {
  // Steps every 0.5 s of wall time for 100 s with a 30 s period: heartbeats at 30, 60 and 90 s, none before.
  fixture f("heartbeat");
  systems::run_progress p(f.options(30), 40, 1000);
  const auto j0 = f.json();
  CHECK(j0["state"] == "running");
  CHECK(j0["exit_status"].is_null());
  CHECK(j0["time"] == 2.0);
  CHECK(j0["eta_seconds"].is_null());  // no progress yet
  std::uint64_t step = 40;
  double t = 2.0;
  for (int k = 1; k <= 200; ++k) {
    f.wall += 0.5;
    t += 0.04;
    p.after_step(t, 0.04, ++step, 1000 + static_cast<std::size_t>(k));
    if (k == 59) CHECK(f.lines.empty());
  }
  REQUIRE(f.lines.size() == 3);
  CHECK(p.heartbeats() == 3);
  // The first at 30 s: step 100, 60 steps in 30 s, particles 1060 then; particle-steps summed per step.
  CHECK(f.lines[0].find("t = 4.4 / 12 s") != std::string::npos);
  CHECK(f.lines[0].find("step 100,") != std::string::npos);
  CHECK(f.lines[0].find("1060 particles") != std::string::npos);
  CHECK(f.lines[0].find(" 2 steps/s") != std::string::npos);
  // The last heartbeat (90 s, step 220) is what progress.json holds.
  const auto j = f.json();
  CHECK(j["case"] == "demo");
  CHECK(j["state"] == "running");
  CHECK(j["step"] == 220);
  CHECK(j["particles"] == 1180);
  CHECK(j["dt"] == 0.04);
  CHECK(j["end_time"] == 12.0);
  CHECK(j["steps_per_second"].get<double>() == doctest::Approx(2.0));
  // Σ particles over steps 161..220 (1121..1180) over 30 s.
  CHECK(j["particle_steps_per_second"].get<double>() == doctest::Approx((1121.0 + 1180.0) / 2 * 60 / 30));
  // 90 s for 7.2 s of the 10 s to simulate: 2.8 s left at that rate.
  CHECK(j["eta_seconds"].get<double>() == doctest::Approx(90.0 * 2.8 / 7.2));
  CHECK(j["wall_seconds"].get<double>() == doctest::Approx(90.0));
  CHECK(j["frame"].is_null());
  p.frame_written(3, 7.5);
  p.finish(0, 12.0, 0.03, 260, 1200);
  const auto e = f.json();
  CHECK(e["state"] == "completed");
  CHECK(e["exit_status"] == 0);
  CHECK(e["time"] == 12.0);
  CHECK(e["eta_seconds"] == 0.0);
  CHECK(e["frame"] == 3);
  CHECK(e["frame_time"] == 7.5);
  CHECK(e["steps_per_second"].get<double>() == doctest::Approx(220.0 / 100.0));  // over the whole run
  p.finish(3, 12.0, 0.03, 260, 1200);  // only the first finish counts
  CHECK(f.json()["state"] == "completed");
}

TEST_CASE("run_progress: the console can be silenced, progress.json is still written") {
  // --quiet: no line at all, but the heartbeats still rewrite progress.json.
  fixture f("quiet");
  systems::run_progress p(f.options(1, false), 0, 10);
  for (int k = 1; k <= 5; ++k) {
    f.wall += 1.0;
    p.after_step(2.0 + k, 0.5, k, 10);
  }
  CHECK(f.lines.empty());
  CHECK(p.heartbeats() == 5);
  CHECK(f.json()["step"] == 5);
}

TEST_CASE("run_progress: exit statuses map to states; an unfinished report ends as failed") {
  // 0 completed, 130 / 143 interrupted, 2, 3 and others failed; a report destroyed unfinished says failed.
  CHECK(systems::run_state_for_exit(0) == "completed");
  CHECK(systems::run_state_for_exit(130) == "interrupted");
  CHECK(systems::run_state_for_exit(143) == "interrupted");
  CHECK(systems::run_state_for_exit(2) == "failed");
  CHECK(systems::run_state_for_exit(3) == "failed");
  fixture f("states");
  {
    systems::run_progress p(f.options(30), 0, 10);
    f.wall += 5;
    p.after_step(3.0, 0.1, 1, 10);
  }
  auto j = f.json();
  CHECK(j["state"] == "failed");
  CHECK(j["exit_status"].is_null());
  CHECK(j["eta_seconds"].is_null());
  {
    systems::run_progress p(f.options(30), 0, 10);
    p.finish(143, 3.0, 0.1, 1, 10);
  }
  j = f.json();
  CHECK(j["state"] == "interrupted");
  CHECK(j["exit_status"] == 143);
}

TEST_CASE("run_progress: a period that is not a positive number is an input error") {
  // --progress-every 0 or -1 names the option.
  fixture f("period");
  for (double bad : {0.0, -1.0, std::nan("")})
    CHECK(swsph::test::message_of<engine::input_error>([&] {
            systems::run_progress p(f.options(bad), 0, 1);
          }).find("--progress-every must be a number of seconds > 0") != std::string::npos);
}

TEST_CASE("run_progress: progress.json is complete JSON at every moment while it is rewritten") {
  // A writer rewrites progress.json hundreds of times (a heartbeat at every step); a reader parsing it
  // meanwhile never sees a missing, empty or half-written file.
  scratch_dir dir("concurrent");
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, bad{0};
  std::thread reader;
  {
    double wall = 0;
    systems::run_progress p(
        {dir.path.string(), "demo", 0.0, 1.0, 1e-3, false, false, {}, [&] { return wall; }}, 0, 100);
    reader = std::thread([&] {
      while (!done) {
        try {
          const auto j = nlohmann::json::parse(slurp(dir / "progress.json"));
          if (!j.contains("state") || !j.contains("time")) ++bad;
        } catch (const nlohmann::json::exception&) {
          ++bad;
        }
        ++reads;
      }
    });
    int k = 0;
    while (k < 500 || reads < 200) {  // rewrites until the reader has looked often enough
      wall += 1.0;
      ++k;
      p.after_step(std::min(1.0, k / 500.0), 1 / 500.0, k, 100);
    }
    p.finish(0, 1.0, 1 / 500.0, k, 100);
  }
  done = true;
  reader.join();
  CHECK(reads >= 200);
  CHECK(bad == 0);
  CHECK(nlohmann::json::parse(slurp(dir / "progress.json"))["state"] == "completed");
}
