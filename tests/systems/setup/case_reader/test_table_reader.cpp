// The table reader's number checks against the build's real type: a finite number beyond float's range
// (1e300) is an input error naming the key in a float build (it became inf, met later as an internal error),
// and read as given in a double build; numbers inside float's range read as given in both.
#include <doctest/doctest.h>

#include <limits>
#include <string>
#include <toml++/toml.h>

#include "engine/real.hpp"
#include "systems/setup/case_reader/table_reader.hpp"

using namespace swsph;
using namespace swsph::systems::case_reader;

namespace {
const std::string file = "case.toml";
const bool float_build = sizeof(real) == 4;
}  // namespace

TEST_CASE("a number beyond the real type's range is an input error naming the key (float build only)") {
  auto tab = toml::parse("spacing = 1e300\nx = [0.0, 1e300]\nslope = [1e300, 0.0]\n");
  table_reader t(file, "bed", tab);
  if (float_build) {
    CHECK_THROWS_WITH_AS(t.positive("spacing"), doctest::Contains("'bed.spacing'"), input_error);
    CHECK_THROWS_WITH_AS(t.range("x"), doctest::Contains("real type"), input_error);
    CHECK_THROWS_WITH_AS(t.numbers("slope", 2), doctest::Contains("'bed.slope'"), input_error);
  } else {
    CHECK(t.positive("spacing") == 1e300);
    CHECK(t.range("x")->second == 1e300);
    CHECK((*t.numbers("slope", 2))[0] == 1e300);
  }
}

TEST_CASE("numbers up to the real type's largest value read as given") {
  const double big = static_cast<double>(std::numeric_limits<real>::max());
  auto tab = toml::table{{"spacing", big}, {"x", toml::array{-big, big}}, {"slope", toml::array{1e30, -0.5}}};
  table_reader t(file, "bed", tab);
  CHECK(t.positive("spacing") == big);
  CHECK(t.range("x")->first == -big);
  CHECK((*t.numbers("slope", 2))[0] == 1e30);
}
