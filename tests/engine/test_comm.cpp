// Proves the one-rank communicator's collectives and the deterministic reductions built on them, the load
// imbalance measure, that the one-part decomposition owns the whole plane, and where bisection places a cut
// (between lattice columns, not through the one the weighted median falls on).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "engine/comm.hpp"
#include "engine/decomposition.hpp"

using namespace swsph::engine;

TEST_CASE("one rank: collectives return its own data") {
  serial_communicator c;
  CHECK(c.rank() == 0);
  CHECK(c.size() == 1);
  CHECK(c.sum(2.5) == 2.5);
  CHECK(c.sum(std::uint64_t{7}) == 7);
  CHECK(c.min(-1.0) == -1.0);
  CHECK(c.max(3.0) == 3.0);
  CHECK(c.exclusive_prefix(std::uint64_t{9}) == 0);
  CHECK(c.any(true));
  CHECK_FALSE(c.any(false));
  CHECK(c.exchange({"abc"}) == std::vector<std::string>{"abc"});
  CHECK(c.all_gather_bytes("xy") == std::vector<std::string>{"xy"});
  CHECK_THROWS_AS(c.exchange({"a", "b"}), std::logic_error);
}

TEST_CASE("a process not started by a launcher gets one rank") {
  if (launched_by_mpi_launcher()) return;  // (under mpirun the MPI tests cover this)
  int argc = 0;
  char** argv = nullptr;
  auto c = make_communicator(argc, argv);
  CHECK(c->size() == 1);
  CHECK(c->describe().find("1 rank") != std::string::npos);
}

TEST_CASE("load imbalance is max over mean minus one") {
  serial_communicator c;
  CHECK(load_imbalance(c, 10.0) == 0.0);
  CHECK(load_imbalance(c, 0.0) == 0.0);
}

TEST_CASE("one part owns every point and box") {
  serial_communicator c;
  auto d = make_decomposition(c, 2, decomposition_method::hilbert);
  const std::vector<double> x{0, 1, 2}, y{0, 0, 5}, w{1, 1, 1};
  const std::vector<std::uint64_t> id{4, 5, 6};
  CHECK(d->partition(x, y, w, id) == std::vector<int>{0, 0, 0});
  CHECK(d->owner_of(1e9, -1e9) == 0);
  CHECK(d->ranks_meeting(0, 0, 1, 1) == std::vector<int>{0});
  CHECK(d->partitions() == 1);
  CHECK(decomposition_method_from_name("bisection") == decomposition_method::bisection);
  CHECK_THROWS_WITH_AS(decomposition_method_from_name("metis"), doctest::Contains("hilbert or bisection"),
                       std::invalid_argument);
  CHECK_THROWS_AS(make_decomposition(c, 3, decomposition_method::hilbert), std::invalid_argument);
}

namespace {
/// The nearest coordinate's distance from `cut`.
double nearest(const std::vector<double>& c, double cut) {
  double d = INFINITY;
  for (double v : c) d = std::min(d, std::abs(v - cut));
  return d;
}
/// The weight of the points left of `cut` (c < cut).
double left_of(const std::vector<double>& c, const std::vector<double>& w, double cut) {
  double l = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] < cut) l += w[i];
  return l;
}
/// The sorted x coordinates (and unit weights) of `columns` columns of 21 points at spacing dx, the points of a
/// column a few ulps apart (a set-up's round-off).
std::pair<std::vector<double>, std::vector<double>> ulp_lattice(int columns, double dx) {
  std::vector<double> c, w;
  for (int i = 0; i < columns; ++i)
    for (int j = 0; j < 21; ++j) {
      c.push_back(i * dx * (1 + 1e-15 * ((j * 7) % 5 - 2)));
      w.push_back(1);
    }
  std::sort(c.begin(), c.end());
  return {c, w};
}

}  // namespace

TEST_CASE("a bisection cut of a lattice runs between two columns, not through the median's column") {
  // 41 columns of 21 points at spacing 0.01, the x coordinates of a column a few ulps apart (a set-up's
  // round-off): the weighted median is a point of column 20, the old cut's place.
  const double dx = 0.01;
  const auto [c, w] = ulp_lattice(41, dx);
  const double median = c[c.size() / 2];
  CHECK(nearest(c, median) == 0);  // the median's coordinate is a point's
  const double spacing = std::sqrt(0.4 * 0.2 / static_cast<double>(c.size()));
  const double cut = place_bisection_cut(c, w, 0.5, spacing);
  CHECK(nearest(c, cut) == doctest::Approx(0.5 * dx));  // half a spacing from every point
  const double left = left_of(c, w, cut);
  CHECK((left == 20 * 21 || left == 21 * 21));
  // 30 % of the weight (258.3): 12 columns (252) left, excess 1.0 %, rather than 13 (273, 5.7 %).
  const double part = place_bisection_cut(c, w, 0.3, spacing);
  CHECK(nearest(c, part) == doctest::Approx(0.5 * dx));
  CHECK(left_of(c, w, part) == 12 * 21);
  // Without a spacing: the widest gaps within 2 % of the share are the columns' (the median's column holds
  // 2.4 %, so none is within 2 %: the gap of least excess, inside the column).
  const double blind = place_bisection_cut(c, w, 0.5, 0);
  CHECK(nearest(c, blind) < 1e-12);
  // 81 columns (each 1.2 % of the points): between columns without a spacing too.
  const auto [c2, w2] = ulp_lattice(81, dx);
  CHECK(nearest(c2, place_bisection_cut(c2, w2, 0.5, 0)) == doctest::Approx(0.5 * dx));
}

TEST_CASE("a bisection cut of scattered points balances them within the tolerance") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> c(5000), w(5000);
  for (auto& v : c) v = u(rng);
  for (auto& v : w) v = 1 + u(rng);
  std::sort(c.begin(), c.end());
  double total = 0;
  for (double v : w) total += v;
  for (const double f : {0.5, 1.0 / 3}) {
    const double cut = place_bisection_cut(c, w, f, std::sqrt(1.0 / 5000));
    const double left = left_of(c, w, cut);
    CHECK(std::max(left / (f * total), (total - left) / ((1 - f) * total)) - 1 <= bisection_tolerance);
    CHECK(nearest(c, cut) > 0);
  }
  // Degenerate sets: no point, one coordinate.
  CHECK(place_bisection_cut({}, {}, 0.5, 1) == 0);
  const std::vector<double> same{2, 2, 2}, ones{1, 1, 1};
  CHECK(place_bisection_cut(same, ones, 0.5, 1) == 2);
  const std::vector<double> two{1, 3}, unit{1, 1};
  CHECK(place_bisection_cut(two, unit, 0.5, 1) == 2);
}

TEST_CASE("bisection on one rank owns every point") {
  serial_communicator c;
  auto d = make_bisection(c, 2);
  const std::vector<double> x{0, 1, 2}, y{0, 0, 5}, w{1, 1, 1};
  const std::vector<std::uint64_t> id{4, 5, 6};
  CHECK(d->partition(x, y, w, id) == std::vector<int>{0, 0, 0});
  CHECK(d->owner_of(1e9, -1e9) == 0);
  CHECK(d->ranks_meeting(0, 0, 1, 1) == std::vector<int>{0});
  CHECK(d->method() == decomposition_method::bisection);
}
