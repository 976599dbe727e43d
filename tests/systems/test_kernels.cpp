// Proves the seven SPH kernels of scheme.md §6 are normalised, have ∂W/∂r consistent with W, reproduce
// unity and a zero gradient sum on lattices in 1-D and 2-D, have the right sign/support/W(0), and that the
// run-time selection by name round-trips (scheme.md Appendix A check 1).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "systems/kernels/kernels.hpp"

namespace {

using namespace swsph;
using namespace swsph::systems;

constexpr bool is_float = sizeof(real) == 4;

/// Tolerance chosen by build: the double value, or the float value when real is float.
constexpr double tol(double double_tol, double float_tol) { return is_float ? float_tol : double_tol; }

/// Exact mass ∫W dV of kernel K in `dim` dimensions: 1, except the Gaussians truncated at q = 3 with their
/// plain (not renormalised) constants — see the header comment of kernels.hpp.
template <class K>
double expected_mass(int dim) {
  const double e9 = std::exp(-9.0);
  if constexpr (std::is_same_v<K, gaussian>) {
    return dim == 1 ? std::erf(3.0) : 1.0 - e9;  // loses 2.2e-5 / 1.2e-4
  } else if constexpr (std::is_same_v<K, super_gaussian>) {
    return dim == 1 ? 1.0 + 3.0 * e9 / std::sqrt(std::numbers::pi) - std::erfc(3.0)  // gains 1.9e-4
                    : 1.0 + 8.0 * e9;                                                // gains 9.9e-4
  } else {
    return 1.0;
  }
}

/// f(0) from the table of scheme.md §6.2.
template <class K>
double expected_f0(int dim) {
  if constexpr (std::is_same_v<K, cubic_spline>) return 2.0 / 3.0;
  if constexpr (std::is_same_v<K, quadratic>) return 0.75;
  if constexpr (std::is_same_v<K, quartic_spline>) return 14.375;
  if constexpr (std::is_same_v<K, quintic_spline>) return 66.0;
  if constexpr (std::is_same_v<K, gaussian>) return 1.0;
  if constexpr (std::is_same_v<K, super_gaussian>) return dim / 2.0 + 1.0;
  if constexpr (std::is_same_v<K, bell>) return 1.0;
  return 0.0;
}

/// Partition-of-unity tolerance with the support radius fixed at 2.4 dx (h = 2.4 dx / κ). A lattice sum
/// is only an approximation of ∫W dV; the error depends on how smooth W is at that h/dx. Observed worst
/// cases (double, lattice and off-lattice points): cubic 0.18 %, quartic 0.006 %, quintic 0.10 %,
/// Gaussian 0.72 %, bell 0.29 % — 1 % for these; super-Gaussian 5.3 % (h = 0.8 dx under-resolves its
/// negative lobe) — 6 %; quadratic 8.5 % (its cusp at q = 0, f'(0) ≠ 0, makes the self term dominate) — 10 %.
template <class K>
double unity_tolerance() {
  if constexpr (std::is_same_v<K, quadratic>) return 0.10;
  if constexpr (std::is_same_v<K, super_gaussian>) return 0.06;
  return 0.01;
}

/// ∫W dV by composite 3-point Gauss-Legendre on q-intervals of width 1/2 (all breakpoints of §6.2 are at
/// multiples of 1/2, so every piece is smooth), in double. 1-D: 2∫W dr; 2-D: 2π∫W r dr.
template <class K>
double kernel_mass(real h, int dim) {
  const K kernel{};
  const double node = std::sqrt(0.6), wgt[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const double xi[3] = {-node, 0.0, node};
  const int segments = static_cast<int>(std::lround(2 * K::support));
  const int sub = 200;  // subintervals per half-unit segment
  const double hd = static_cast<double>(h), dr = 0.5 * hd / sub;
  double sum = 0;
  for (int s = 0; s < segments * sub; ++s) {
    const double mid = (s + 0.5) * dr;
    for (int g = 0; g < 3; ++g) {
      const double r = mid + 0.5 * dr * xi[g];
      const double wv = kernel.w(static_cast<real>(r), h, dim);
      sum += wgt[g] * 0.5 * dr * (dim == 1 ? 2.0 * wv : 2.0 * std::numbers::pi * r * wv);
    }
  }
  return sum;
}

/// Σ_j V_j W(|x − x_j|, h) over a square lattice of spacing dx (V_j = dx^dim) around the point x.
template <class K>
double lattice_sum(double x, double y, double dx, real h, int dim) {
  const K kernel{};
  const int n = static_cast<int>(std::ceil(K::support * h / dx)) + 2;
  double sum = 0;
  for (int i = -n; i <= n; ++i) {
    const int jn = dim == 1 ? 0 : n;
    for (int j = -jn; j <= jn; ++j) {
      const double rx = x - i * dx, ry = dim == 1 ? 0.0 : y - j * dx;
      const real r = static_cast<real>(std::sqrt(rx * rx + ry * ry));
      sum += kernel.w(r, h, dim) * (dim == 1 ? dx : dx * dx);
    }
  }
  return sum;
}

}  // namespace

#define SWSPH_ALL_KERNELS \
  cubic_spline, quadratic, quartic_spline, quintic_spline, gaussian, super_gaussian, bell

TEST_CASE_TEMPLATE("kernel integrates to one (truncated Gaussians to their stated mass)", K,
                   SWSPH_ALL_KERNELS) {
  for (const int dim : {1, 2}) {
    for (const real h : {real(0.3), real(1), real(2.7)}) {
      CAPTURE(dim);
      CAPTURE(h);
      CHECK(std::abs(kernel_mass<K>(h, dim) - expected_mass<K>(dim)) < tol(1e-6, 2e-6));
    }
  }
  // The truncation losses quoted in scheme.md §6.2 for the plain Gaussian.
  if constexpr (std::is_same_v<K, gaussian>) {
    CHECK(1.0 - expected_mass<K>(1) == doctest::Approx(2.2e-5).epsilon(0.01));
    CHECK(1.0 - expected_mass<K>(2) == doctest::Approx(1.2e-4).epsilon(0.03));
  }
}

TEST_CASE_TEMPLATE("dw is the radial derivative of w (central difference)", K, SWSPH_ALL_KERNELS) {
  const K kernel{};
  // Double: step 1e-5 h, relative 1e-5 with a floor of 1e-3 max|∂W/∂r| where ∂W/∂r crosses zero (q = 0,
  // the super-Gaussian's minimum, the support end). Float: round-off eps|W|/step dominates (worst for the
  // quintic near q = 0, whose truncated powers 243 − 192 + 15 cancel: ~3e-4 of the peak slope), so step
  // 3e-3 h, relative 2e-3 with a floor of 0.25 max|∂W/∂r| (i.e. an absolute 5e-4 of the peak slope).
  const double step_q = tol(1e-5, 3e-3), rel = tol(1e-5, 2e-3), floor = tol(1e-3, 0.25);
  for (const int dim : {1, 2}) {
    const real h = real(0.7);
    double peak = 0;  // max |∂W/∂r|
    for (int s = 0; s <= 1000; ++s)
      peak = std::max(peak, std::abs(double(kernel.dw(real(s * 0.001 * K::support * h), h, dim))));
    for (int s = 1; s < 400; ++s) {
      const double q = s * K::support / 400.0;
      const double to_break = std::abs(q * 2 - std::round(q * 2)) / 2;  // breakpoints at multiples of 1/2
      if (to_break < 3 * step_q) continue;
      if (K::support - q < 3 * step_q) continue;
      // Difference over the representable abscissae actually used, so rounding of r ± d does not count.
      const real r = real(q * h), rp = real(q * h + step_q * h), rm = real(q * h - step_q * h);
      const double fd =
          (double(kernel.w(rp, h, dim)) - double(kernel.w(rm, h, dim))) / (double(rp) - double(rm));
      const double exact = kernel.dw(r, h, dim);
      CAPTURE(dim);
      CAPTURE(q);
      CHECK(std::abs(fd - exact) <= rel * std::max(std::abs(exact), floor * peak));
      // eval and the compile-time-dimension forms agree with w/dw
      const kernel_value v = kernel.eval(r, h, dim);
      CHECK(v.w == kernel.w(r, h, dim));
      CHECK(v.dw == doctest::Approx(exact).epsilon(tol(1e-14, 1e-6)));
      if (dim == 1) {
        CHECK(kernel.template w<1>(r, h) == v.w);
        CHECK(kernel.template dw<1>(r, h) == v.dw);
      } else {
        CHECK(kernel.template w<2>(r, h) == v.w);
        CHECK(kernel.template dw<2>(r, h) == v.dw);
      }
    }
  }
}

TEST_CASE_TEMPLATE("partition of unity on a lattice, support radius 2.4 dx", K, SWSPH_ALL_KERNELS) {
  const double dx = 0.1;
  const real h = real(1.2 * dx * 2 / K::support);  // κh = 2.4 dx (Lucy: h = 2.4 dx)
  const double t = unity_tolerance<K>();
  for (const int dim : {1, 2}) {
    CAPTURE(dim);
    CHECK(lattice_sum<K>(0.0, 0.0, dx, h, dim) == doctest::Approx(1.0).epsilon(t));  // lattice point
    CHECK(lattice_sum<K>(0.37 * dx, 0.21 * dx, dx, h, dim) ==
          doctest::Approx(1.0).epsilon(t));                                                    // off lattice
    CHECK(lattice_sum<K>(0.5 * dx, 0.5 * dx, dx, h, dim) == doctest::Approx(1.0).epsilon(t));  // cell centre
  }
}

TEST_CASE_TEMPLATE("zero gradient sum at a lattice point", K, SWSPH_ALL_KERNELS) {
  const K kernel{};
  const double dx = 0.1, x0 = 0.3, y0 = -0.7;  // the lattice point i is not at the origin
  const real h = real(1.2 * dx * 2 / K::support);
  const int n = static_cast<int>(std::ceil(K::support * h / dx)) + 2;
  // ∇_i W(x_i − x_j) = ∂W/∂r (x_i − x_j)/r; the self term (r = 0) contributes nothing.
  for (const int dim : {1, 2}) {
    const double vol = dim == 1 ? dx : dx * dx;
    double gx = 0, gy = 0, gabs = 0;
    for (int i = -n; i <= n; ++i) {
      for (int j = dim == 1 ? 0 : -n; j <= (dim == 1 ? 0 : n); ++j) {
        if (i == 0 && j == 0) continue;
        const real rx = real(x0) - real(x0 + i * dx);
        const real ry = dim == 1 ? real(0) : real(y0) - real(y0 + j * dx);
        const real r = std::sqrt(rx * rx + ry * ry);
        const real dw = kernel.dw(r, h, dim);
        gx += double(dw * rx / r) * vol;
        gy += double(dw * ry / r) * vol;
        gabs += std::abs(double(dw)) * vol;
      }
    }
    CAPTURE(dim);
    REQUIRE(gabs > 0);
    CHECK(std::abs(gx) <= tol(1e-10, 1e-5) * gabs);
    CHECK(std::abs(gy) <= tol(1e-10, 1e-5) * gabs);
  }
}

TEST_CASE_TEMPLATE("sign, support and W(0)", K, SWSPH_ALL_KERNELS) {
  const K kernel{};
  const real h = real(0.9);
  for (const int dim : {1, 2}) {
    CAPTURE(dim);
    const double zero_crossing = std::sqrt(dim / 2.0 + 1.0);  // super-Gaussian only
    for (int s = 0; s < 1000; ++s) {
      const double q = s * K::support / 1000.0;
      const double wv = kernel.w(real(q * h), h, dim);
      if constexpr (std::is_same_v<K, super_gaussian>) {
        if (q < zero_crossing - 1e-3) CHECK(wv > 0);
        if (q > zero_crossing + 1e-3) CHECK(wv < 0);
      } else {
        CHECK(wv >= 0);
      }
    }
    // W and ∂W/∂r vanish at and beyond the support radius κh.
    for (const double f : {1.0, 1.001, 1.5, 10.0}) {
      CHECK(kernel.w(real(f * K::support * h), h, dim) == real(0));
      CHECK(kernel.dw(real(f * K::support * h), h, dim) == real(0));
    }
    // W(0,h) = σ_d f(0) / h^d with f(0) from the table.
    const double sigma = dim == 1 ? K::sigma_1 : K::sigma_2;
    CHECK(kernel.w(0, h, dim) ==
          doctest::Approx(sigma * expected_f0<K>(dim) / std::pow(double(h), dim)).epsilon(tol(1e-14, 1e-6)));
  }
  CHECK(K::support == kernel_support(kernel_from_name(K::name)));
}

TEST_CASE("cubic spline W(0,h): 10/(7 pi h^2) in 2-D, 2/(3h) in 1-D (scheme.md §6.1)") {
  const cubic_spline k{};
  for (const double h : {0.05, 1.0, 3.0}) {
    CHECK(k.w(0, real(h), 2) ==
          doctest::Approx(10.0 / (7.0 * std::numbers::pi * h * h)).epsilon(tol(1e-14, 1e-6)));
    CHECK(k.w(0, real(h), 1) == doctest::Approx(2.0 / (3.0 * h)).epsilon(tol(1e-14, 1e-6)));
  }
}

TEST_CASE("support factors and names") {
  CHECK(cubic_spline::support == 2);
  CHECK(quadratic::support == 2);
  CHECK(quartic_spline::support == real(2.5));
  CHECK(quintic_spline::support == 3);
  CHECK(gaussian::support == 3);
  CHECK(super_gaussian::support == 3);
  CHECK(bell::support == 1);
  CHECK(kernel_name(kernel_kind::quintic_spline) == "quintic_spline");
}

TEST_CASE("kernel_from_name round trip and with_kernel dispatch") {
  for (const kernel_kind k : all_kernel_kinds) {
    CHECK(kernel_from_name(kernel_name(k)) == k);
    // with_kernel hands the matching type to the callable.
    const std::string_view via_type = with_kernel(k, [](auto kernel) { return decltype(kernel)::name; });
    CHECK(via_type == kernel_name(k));
    const real w0 = with_kernel(k, [](auto kernel) { return kernel.w(0, 1, 2); });
    CHECK(w0 > 0);
  }
  CHECK(kernel_from_name("cubic_spline") == kernel_kind::cubic_spline);
  CHECK(kernel_from_name("bell") == kernel_kind::bell);
}

TEST_CASE("unknown kernel name throws, listing the valid names") {
  CHECK_THROWS_AS(kernel_from_name("cubic"), std::invalid_argument);
  CHECK_THROWS_AS(kernel_from_name(""), std::invalid_argument);
  try {
    kernel_from_name("wendland");
    FAIL("kernel_from_name did not throw");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    CHECK(message.find("wendland") != std::string::npos);
    for (const kernel_kind k : all_kernel_kinds) {
      CAPTURE(kernel_name(k));
      CHECK(message.find(kernel_name(k)) != std::string::npos);
    }
  }
}

TEST_CASE("the vector evaluation of every kernel equals the scalar one lane by lane") {
  // W and ∂W/∂r of eval_inv on engine::vreal against eval/dw on real, to 4 ulp (a vector FMA may round once
  // where the scalar code rounds twice), for r across and beyond the support, in 1-D and 2-D.
  using engine::vreal;
  for (auto kind : all_kernel_kinds)
    with_kernel(kind, [&](auto kern) {
      using K = decltype(kern);
      CAPTURE(K::name);
      for (int dim : {1, 2}) {
        const real h = real(0.37);
        const vreal r([&](auto l) { return real(0.13) * h * static_cast<real>(l) * real(3.1); });
        const auto v = K::eval_inv(r, vreal(real(1) / h), dim);
        const vreal dw = K::dw_inv(r, vreal(real(1) / h), dim);
        for (std::size_t l = 0; l < engine::lanes; ++l) {
          const auto s = kern.eval(real(r[l]), h, dim);
          const double scale = std::abs(double(s.w)) + std::abs(double(s.dw)) + 1e-300;
          const double ulp4 = 4 * std::numeric_limits<real>::epsilon() * scale;
          CHECK(std::abs(double(v.f[l]) - double(s.w)) <= ulp4);
          CHECK(std::abs(double(v.df[l]) - double(s.dw)) <= ulp4);
          CHECK(std::abs(double(dw[l]) - double(kern.dw(real(r[l]), h, dim))) <= ulp4);
        }
      }
    });
}
