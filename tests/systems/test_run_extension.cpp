// Proves the case of an extended run: only time and output keys may change, the old end stays an output
// time, output_times add to the checkpoint's, and output times before the restart may not move.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "engine/error.hpp"
#include "systems/solver/run_extension.hpp"
#include "test_support.hpp"

using namespace swsph;
using swsph::test::message_of;

namespace {

/// The 1-D dry dam break (50 s, outputs every 10 s) as a checkpoint carries it, here run to 25 s with an
/// extra output at 5 s.
systems::case_config saved_case() {
  return systems::load_case(std::string(SWSPH_SOURCE_DIR) + "/cases/dam_break_1d_dry/case.toml",
                            {"time.end=25", "time.output_times=[5]"});
}

}  // namespace

TEST_CASE("extended_case: a later end keeps the old end and the earlier output times") {
  // 25 s is no multiple of 10 s: it is added to output_times, beside the 5 s of the checkpoint's case.
  const auto saved = saved_case();
  const auto c = systems::extended_case(saved, {"time.end=60"});
  CHECK(c.t_end == 60);
  CHECK(systems::output_stops(c) == std::vector<double>{5, 10, 20, 25, 30, 40, 50, 60});
  // The overrides of the checkpoint come first, then the changes, so a checkpoint of c extends again.
  REQUIRE(c.overrides.size() >= 3);
  CHECK(c.overrides[0] == "time.end=25");
  CHECK(c.overrides[2] == "time.end=60");
  CHECK(c.source == saved.source);
  // More output times add to the checkpoint's.
  const auto more = systems::extended_case(saved, {"time.end=60", "time.output_times=[33, 45]"});
  CHECK(systems::output_stops(more) == std::vector<double>{5, 10, 20, 25, 30, 33, 40, 45, 50, 60});
  CHECK_NOTHROW(systems::check_extension(saved, more, 25.0));
}

TEST_CASE("extended_case: keys other than time and output times are refused") {
  // A changed physics key would not be a continuation of the saved run; the message names the allowed keys.
  const auto msg =
      message_of<engine::input_error>([] { systems::extended_case(saved_case(), {"physics.gravity=9.7"}); });
  CHECK(msg.find("--set 'physics.gravity=9.7' cannot change a restarted run") != std::string::npos);
  CHECK(msg.find("time.end, time.output_interval, time.output_times, output.vtu_times") != std::string::npos);
}

TEST_CASE("check_extension: the end must be later and the output times before the restart must stay") {
  // An end before the checkpoint's time, or an output interval that moves frames already written, is refused.
  const auto saved = saved_case();
  const auto earlier = systems::extended_case(saved, {"time.end=20"});
  CHECK(message_of<engine::input_error>([&] {
          systems::check_extension(saved, earlier, 25.0);
        }).find("the checkpoint is at t = 25 s; the end of a continued run must be later") !=
        std::string::npos);
  const auto moved = systems::extended_case(saved, {"time.end=60", "time.output_interval=4"});
  CHECK(message_of<engine::input_error>([&] {
          systems::check_extension(saved, moved, 25.0);
        }).find("cannot change the output times up to then") != std::string::npos);
  // The same interval change is fine from a checkpoint before the first output time (3 s): no frame moves.
  CHECK_NOTHROW(systems::check_extension(saved, moved, 3.0));
}
