// Proves the frame numbering (frame k = k-th output time, 0 = t = 0), file names, outputs.json, and that a
// restart into the same directory keeps the earlier frames and refuses output times that renumber them.
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/error.hpp"
#include "systems/output/output_frames.hpp"
#include "test_support.hpp"

using namespace swsph;
using swsph::test::scratch_dir;
using swsph::test::slurp;

namespace {

/// A case ending at 1 s with outputs every 0.25 s plus one at 0.1 s, and a gauge.
systems::case_config demo_case() {
  systems::case_config c;
  c.name = "demo";
  c.t_end = 1.0;
  c.output_interval = 0.25;
  c.output_times = {0.1};
  c.gauges.push_back({"g1", 0.5, 0.5, "g1_m"});
  return c;
}

}  // namespace

TEST_CASE("output_frames: frame k is the k-th output time, frame 0 is t = 0") {
  // Output times 0, 0.1, 0.25, 0.5, 0.75, 1 are frames 0..5; a time between two is numbered as the next.
  scratch_dir dir("frames");
  const systems::output_frames f(demo_case(), dir.path.string(), 0.0);
  CHECK(f.output_times() == std::vector<double>{0.0, 0.1, 0.25, 0.5, 0.75, 1.0});
  CHECK(f.frame_at(0.0) == 0);
  CHECK(f.frame_at(0.1) == 1);
  CHECK(f.frame_at(0.25) == 2);
  CHECK(f.frame_at(0.5 + 1e-12) == 3);
  CHECK(f.frame_at(1.0) == 5);
  CHECK(f.frame_at(0.3) == 3);
  CHECK(f.is_output_time(0.75));
  CHECK_FALSE(f.is_output_time(0.3));
  CHECK(systems::output_frames::file_name("fluid", 3, "vtu") == "fluid_0003.vtu");
  CHECK(systems::output_frames::file_name("depth", 12345, "asc") == "depth_12345.asc");
}

TEST_CASE("output_frames: outputs.json lists the frames with their times and files") {
  // Files of one time form one frame; a failure snapshot is marked; series and maxima are listed.
  scratch_dir dir("json");
  systems::output_frames f(demo_case(), dir.path.string(), 0.0);
  f.add_file(0.0, "fluid_0000.vtu");
  f.add_file(0.0, "depth_0000.asc");
  f.add_file(0.1, "fluid_0001.vtu");
  f.add_file(0.1, "fluid_0001.vtu");  // listed once
  f.add_running_maximum("max_depth.asc");
  f.add_file(0.3, "fluid_0003.vtu");  // the state at a failure between 0.25 and 0.5
  f.write();
  const auto j = nlohmann::json::parse(slurp(dir / "outputs.json"));
  CHECK(j["case"] == "demo");
  CHECK(j["output_times"].size() == 6);
  REQUIRE(j["frames"].size() == 3);
  CHECK(j["frames"][0]["frame"] == 0);
  CHECK(j["frames"][0]["time"] == 0.0);
  CHECK(j["frames"][0]["files"] == nlohmann::json::array({"fluid_0000.vtu", "depth_0000.asc"}));
  CHECK(j["frames"][1]["frame"] == 1);
  CHECK(j["frames"][1]["time"] == 0.1);
  CHECK(j["frames"][1]["files"].size() == 1);
  CHECK_FALSE(j["frames"][1].contains("output_time"));
  CHECK(j["frames"][2]["frame"] == 3);
  CHECK(j["frames"][2]["output_time"] == false);
  CHECK(j["running_maxima"] == nlohmann::json::array({"max_depth.asc"}));
  bool gauges = false;
  for (const auto& s : j["series"]) gauges = gauges || s["file"] == "gauges.csv";
  CHECK(gauges);
}

TEST_CASE("output_frames: a restart keeps the frames up to its time and continues the numbering") {
  // Frames 0..3 written; a restart at 0.25 keeps 0..2 (frame 3 is written again) and numbers on from 3.
  scratch_dir dir("restart");
  {
    systems::output_frames f(demo_case(), dir.path.string(), 0.0);
    for (double t : {0.0, 0.1, 0.25, 0.5}) f.add_file(t, "x");
    f.write();
  }
  auto c = demo_case();
  c.t_end = 2.0;  // extended: more output times after the old end
  systems::output_frames r(c, dir.path.string(), 0.25);
  REQUIRE(r.frames().size() == 3);
  CHECK(r.frames().back().index == 2);
  CHECK(r.frame_at(0.5) == 3);
  CHECK(r.frame_at(2.0) == 9);
  CHECK(r.frames()[1].time == 0.1);
  // Output times that renumber the kept frames are refused, naming outputs.json.
  auto moved = demo_case();
  moved.output_times = {0.2};
  const auto msg = swsph::test::message_of<engine::input_error>(
      [&] { systems::output_frames bad(moved, dir.path.string(), 0.25); });
  CHECK(msg.find("outputs.json") != std::string::npos);
  CHECK(msg.find("frame 1 at t = 0.1 s is not frame 1 of this run's output times") != std::string::npos);
  // A file that is not an outputs.json is an input error too.
  { std::ofstream(dir / "outputs.json") << "{not json"; }
  CHECK(swsph::test::message_of<engine::input_error>([&] {
          systems::output_frames bad(c, dir.path.string(), 0.25);
        }).find("is not an outputs.json written by swsph") != std::string::npos);
}

TEST_CASE("keep_series_before: a restart keeps a series' header and the rows before its time") {
  // Rows at 0, 0.1, 0.2, 0.3; a restart at 0.2 keeps 0 and 0.1; another header or no file is left alone.
  scratch_dir dir("series");
  const auto path = (dir / "mass_balance.csv").string();
  { std::ofstream(path) << "time,m\n0,1\n0.1,1\n0.2,1\n0.3,1\n"; }
  CHECK(systems::keep_series_before(path, "time,m", 0.2));
  CHECK(slurp(path) == "time,m\n0,1\n0.1,1\n");
  CHECK_FALSE(systems::keep_series_before(path, "time,other", 0.05));
  CHECK(slurp(path) == "time,m\n0,1\n0.1,1\n");
  CHECK_FALSE(systems::keep_series_before((dir / "none.csv").string(), "time,m", 0.2));
  CHECK_FALSE(std::filesystem::exists(dir / "none.csv"));
}
