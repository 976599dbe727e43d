// Proves the quasi-steady weir drain (systems/analytic/weir_drain.hpp) integrates its law: the closed form for
// a rectangular reservoir, the wet length of a sloping bed, critical depth at the crest, and its input checks.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "systems/analytic/weir_drain.hpp"

namespace {

using swsph::systems::analytic::weir_drain;

constexpr double g = 9.81;

/// n cell centres of equal width over [a, b] and the bed f there.
template <class F>
void sample(double a, double b, int n, F f, std::vector<double>& x, std::vector<double>& z) {
  x.clear();
  z.clear();
  const double w = (b - a) / n;
  for (int k = 0; k < n; ++k) {
    x.push_back(a + (k + 0.5) * w);
    z.push_back(f(x.back()));
  }
}

}  // namespace

TEST_CASE("weir_drain: a rectangular reservoir follows H = (H0^-1/2 + sqrt(g) (2/3)^1.5 t / (2W))^-2") {
  std::vector<double> x, z;
  sample(0, 30, 3000, [](double) { return -1.0; }, x, z);  // floor 1 m below the crest, 30 m long
  const double H0 = 0.8;
  const weir_drain w(x, z, 0.0, H0, g, 400.0);
  CHECK(w.wet_length(0.5) == doctest::Approx(30).epsilon(1e-12));
  const double k = std::sqrt(g) * std::pow(2.0 / 3.0, 1.5);
  for (const double t : {0.0, 10.0, 55.5, 200.0, 400.0}) {
    const double H = std::pow(1 / std::sqrt(H0) + k * t / (2 * 30), -2);
    CHECK(w.surface(t) == doctest::Approx(H).epsilon(1e-9));
    CHECK(w.crest_depth(t) == doctest::Approx(2 * H / 3).epsilon(1e-9));
  }
  CHECK(w.surface(1e6) == w.surface(400.0));  // held beyond the end
}

TEST_CASE("weir_drain: wet length of the cosine hump's upstream side, and a drain that slows as H falls") {
  // cases/hump_drain: b = 0 on 0..20, 1 + cos(2π(x − 40)/40) on 20..40 (crest 2 m at x = 40), surface 3 m.
  auto bed = [](double x) { return x < 20 ? 0.0 : 1 + std::cos(2 * std::numbers::pi * (x - 40) / 40); };
  std::vector<double> x, z;
  sample(0, 40, 40000, bed, x, z);
  const weir_drain w(x, z, 2.0, 3.0, g, 300.0);
  // b < η on the hump where cos(2π(x − 40)/40) < η − 1: x < 40 − 20 acos(η − 1)/π.
  for (const double eta : {0.5, 1.0, 1.9, 2.5}) {
    const double exact = eta >= 2 ? 40.0 : (eta <= 0 ? 0.0 : 40 - 20 * std::acos(eta - 1) / std::numbers::pi);
    CHECK(w.wet_length(eta) == doctest::Approx(exact).epsilon(1e-4));
  }
  // The head falls monotonically, never below the crest, and ever more slowly (dH/dt ∝ −H^{3/2}).
  double prev = w.surface(0), prev_rate = 1e300;
  for (double t = 10; t <= 300; t += 10) {
    const double s = w.surface(t);
    CHECK(s < prev);
    CHECK(s > 2.0);
    CHECK(prev - s < prev_rate);
    prev_rate = prev - s;
    prev = s;
  }
  // Over a 40 m wet length at H ≈ 0.02 m the crest depth is about a centimetre at 300 s.
  CHECK(w.crest_depth(300) > 0.005);
  CHECK(w.crest_depth(300) < 0.02);
}

TEST_CASE("weir_drain: bad input") {
  const std::vector<double> one{0.0}, two{0.0, 1.0}, three{0.0, 1.0, 2.0};
  CHECK_THROWS_AS(weir_drain(one, one, 0, 1, g, 10), std::invalid_argument);
  CHECK_THROWS_AS(weir_drain(two, three, 0, 1, g, 10), std::invalid_argument);
  CHECK_THROWS_AS(weir_drain(two, two, 0, 1, g, 10, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(weir_drain(two, two, 0, 1, g, -1), std::invalid_argument);
  CHECK_THROWS_AS(weir_drain(two, two, 0, 1, 0.0, 10), std::invalid_argument);
}
