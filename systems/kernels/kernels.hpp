#pragma once
/// \file kernels.hpp
/// The seven SPH smoothing kernels of scheme.md §6.1 (cubic B-spline, as used by the code) and §6.2 (the
/// kernels compared by the seed: quadratic, quartic and quintic B-splines, Gaussian, super-Gaussian, Lucy's
/// bell), as stateless inline evaluators, plus a run-time selection (`kernel_kind`, `with_kernel`).
///
/// Every kernel has the form W(r,h) = σ_d h^{-d} f(q), q = r/h (scheme.md §6.2, Liu & Liu 2003 conventions),
/// so ∂W/∂r = σ_d h^{-d-1} f'(q). Here d = 1 or 2 (the scheme's d_m). The support radius is κh with the
/// kernel's support factor κ; W and ∂W/∂r are exactly 0 for r ≥ κh (callers still test r² < κ²h², §6.1).
///
/// The Gaussian and super-Gaussian are truncated at q = 3 and keep the plain constants of the table
/// (σ_1 = 1/√π, σ_2 = 1/π), NOT renormalised: the truncated Gaussian integrates to erf(3) = 1 − 2.2e-5 in 1-D
/// and 1 − e^{-9} = 1 − 1.2e-4 in 2-D. The super-Gaussian's cut-off tail is negative, so truncation *adds*
/// mass: it integrates to 1 + 3e^{-9}/√π − erfc(3) = 1 + 1.9e-4 in 1-D and 1 + 8e^{-9} = 1 + 9.9e-4 in 2-D.
///
/// The B-splines are written in truncated-power form, f = Σ c_k max(b_k − q, 0)^n, which reproduces the
/// piecewise definitions of §6.2 exactly and needs no branch; r must be ≥ 0.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "engine/real.hpp"
#include "engine/simd.hpp"

namespace swsph::systems {

/// W and ∂W/∂r of one kernel evaluation, returned together by `eval` (cheaper than two calls).
struct kernel_value {
  real w;   ///< W(r,h)
  real dw;  ///< ∂W/∂r (r,h); ≤ 0 for the monotone kernels
};

/// The dimensionless shape f(q) and its derivative f'(q) (scheme.md §6.2, W = σ_d h^{-d} f(q)), for a scalar
/// or a vector (engine::vreal) q.
template <class T>
struct shape_value_t {
  T f;   ///< f(q)
  T df;  ///< f'(q) = df/dq
};
/// The scalar shape value.
using shape_value = shape_value_t<real>;

/// Shared W / ∂W/∂r / eval machinery for a kernel `K` of the form σ_d h^{-d} f(q) (scheme.md §6.2).
/// `K` provides `sigma_1`, `sigma_2` and `static shape_value shape(real q, int dim)`.
template <class K>
struct radial_kernel {
  /// Normalisation constant σ_d for dimension `dim` (1 or 2), from the table of scheme.md §6.2.
  static constexpr real sigma(int dim) { return dim == 1 ? K::sigma_1 : K::sigma_2; }

  /// W(r,h) in `dim` dimensions (1 or 2); 0 for r ≥ κh.
  real w(real r, real h, int dim) const {
    const real ih = real(1) / h;
    const real norm = dim == 1 ? K::sigma_1 * ih : K::sigma_2 * ih * ih;
    return norm * K::shape(r * ih, dim).f;
  }

  /// ∂W/∂r (r,h) in `dim` dimensions (1 or 2); 0 for r ≥ κh.
  real dw(real r, real h, int dim) const {
    const real ih = real(1) / h;
    const real norm = dim == 1 ? K::sigma_1 * ih * ih : K::sigma_2 * ih * ih * ih;
    return norm * K::shape(r * ih, dim).df;
  }

  /// W and ∂W/∂r together, sharing q, h^{-d} and the shape evaluation.
  kernel_value eval(real r, real h, int dim) const {
    const real ih = real(1) / h;
    const real norm = dim == 1 ? K::sigma_1 * ih : K::sigma_2 * ih * ih;
    const shape_value s = K::shape(r * ih, dim);
    return {norm * s.f, norm * ih * s.df};
  }

  /// Compile-time-dimension W(r,h) (`Dim` = 1 or 2) for hot loops written per dimension.
  template <int Dim>
  real w(real r, real h) const {
    static_assert(Dim == 1 || Dim == 2, "kernels are defined for 1-D and 2-D");
    return eval<Dim>(r, h).w;
  }

  /// Compile-time-dimension ∂W/∂r (r,h) (`Dim` = 1 or 2).
  template <int Dim>
  real dw(real r, real h) const {
    static_assert(Dim == 1 || Dim == 2, "kernels are defined for 1-D and 2-D");
    return eval<Dim>(r, h).dw;
  }

  /// ∂W/∂r for a vector or scalar r (T = real or engine::vreal) with 1/h given: the same operations as dw(),
  /// so a scalar call is bit-identical to it (SIMD neighbour passes, engine/simd.hpp).
  template <class T>
  SWSPH_SIMD_INLINE static T dw_inv(T r, T ih, int dim) {
    const T norm = dim == 1 ? K::sigma_1 * ih * ih : K::sigma_2 * ih * ih * ih;
    return norm * K::shape(r * ih, dim).df;
  }

  /// W and ∂W/∂r for a vector or scalar r with 1/h given: the same operations as eval().
  template <class T>
  SWSPH_SIMD_INLINE static shape_value_t<T> eval_inv(T r, T ih, int dim) {
    const T norm = dim == 1 ? K::sigma_1 * ih : K::sigma_2 * ih * ih;
    const shape_value_t<T> s = K::shape(r * ih, dim);
    return {norm * s.f, norm * ih * s.df};
  }

  /// Compile-time-dimension W and ∂W/∂r together (`Dim` = 1 or 2).
  template <int Dim>
  kernel_value eval(real r, real h) const {
    static_assert(Dim == 1 || Dim == 2, "kernels are defined for 1-D and 2-D");
    const real ih = real(1) / h;
    const real norm = Dim == 1 ? K::sigma_1 * ih : K::sigma_2 * ih * ih;
    const shape_value s = K::shape(r * ih, Dim);
    return {norm * s.f, norm * ih * s.df};
  }
};

namespace detail {
/// π in the build's real type.
inline constexpr real pi = std::numbers::pi_v<real>;
/// max(b − q, 0): the truncated-power building block of the B-splines (scalar or vector q).
template <class T>
SWSPH_SIMD_INLINE constexpr T tp(real b, T q) {
  return engine::vmax(T(b) - q, T(0));
}
}  // namespace detail

/// Cubic B-spline (Monaghan & Lattanzio 1985), scheme.md §6.1: f = (2−q)³/6 − 4(1−q)³/6 (truncated powers),
/// κ = 2, σ_1 = 1, σ_2 = 15/(7π).
struct cubic_spline : radial_kernel<cubic_spline> {
  static constexpr std::string_view name = "cubic_spline";      ///< name used in case files
  static constexpr real support = 2;                            ///< support factor κ (radius κh)
  static constexpr real sigma_1 = 1;                            ///< σ_1
  static constexpr real sigma_2 = real(15) / (7 * detail::pi);  ///< σ_2

  /// f(q) and f'(q) of §6.1.
  template <class T>
  SWSPH_SIMD_INLINE static constexpr shape_value_t<T> shape(T q, int /*dim*/) {
    const T a = detail::tp(2, q), b = detail::tp(1, q);
    return {(a * a * a - real(4) * b * b * b) * (real(1) / 6), -real(0.5) * a * a + real(2) * b * b};
  }
};

/// Quadratic kernel (Johnson, Stryk & Beissel 1996), scheme.md §6.2: f = 3q²/16 − 3q/4 + 3/4 = (3/16)(2−q)²,
/// κ = 2, σ_1 = 1, σ_2 = 2/π. Note f'(0) = −3/4 ≠ 0.
struct quadratic : radial_kernel<quadratic> {
  static constexpr std::string_view name = "quadratic";  ///< name used in case files
  static constexpr real support = 2;                     ///< support factor κ (radius κh)
  static constexpr real sigma_1 = 1;                     ///< σ_1
  static constexpr real sigma_2 = 2 / detail::pi;        ///< σ_2

  /// f(q) and f'(q) of §6.2.
  template <class T>
  SWSPH_SIMD_INLINE static constexpr shape_value_t<T> shape(T q, int /*dim*/) {
    const T a = detail::tp(2, q);
    return {real(3) / 16 * a * a, -real(3) / 8 * a};
  }
};

/// Quartic B-spline (Morris 1996), scheme.md §6.2: f = (2.5−q)⁴ − 5(1.5−q)⁴ + 10(0.5−q)⁴ (truncated powers),
/// κ = 2.5, σ_1 = 1/24, σ_2 = 96/(1199π).
struct quartic_spline : radial_kernel<quartic_spline> {
  static constexpr std::string_view name = "quartic_spline";       ///< name used in case files
  static constexpr real support = real(2.5);                       ///< support factor κ (radius κh)
  static constexpr real sigma_1 = real(1) / 24;                    ///< σ_1
  static constexpr real sigma_2 = real(96) / (1199 * detail::pi);  ///< σ_2

  /// f(q) and f'(q) of §6.2.
  template <class T>
  SWSPH_SIMD_INLINE static constexpr shape_value_t<T> shape(T q, int /*dim*/) {
    const T a = detail::tp(real(2.5), q), b = detail::tp(real(1.5), q), c = detail::tp(real(0.5), q);
    const T a2 = a * a, b2 = b * b, c2 = c * c;
    return {a2 * a2 - real(5) * b2 * b2 + real(10) * c2 * c2, real(-4) * a2 * a + real(20) * b2 * b - real(40) * c2 * c};
  }
};

/// Quintic B-spline (Morris 1996), scheme.md §6.2: f = (3−q)⁵ − 6(2−q)⁵ + 15(1−q)⁵ (truncated powers),
/// κ = 3, σ_1 = 1/120, σ_2 = 7/(478π).
struct quintic_spline : radial_kernel<quintic_spline> {
  static constexpr std::string_view name = "quintic_spline";     ///< name used in case files
  static constexpr real support = 3;                             ///< support factor κ (radius κh)
  static constexpr real sigma_1 = real(1) / 120;                 ///< σ_1
  static constexpr real sigma_2 = real(7) / (478 * detail::pi);  ///< σ_2

  /// f(q) and f'(q) of §6.2.
  template <class T>
  SWSPH_SIMD_INLINE static constexpr shape_value_t<T> shape(T q, int /*dim*/) {
    const T a = detail::tp(3, q), b = detail::tp(2, q), c = detail::tp(1, q);
    const T a4 = a * a * a * a, b4 = b * b * b * b, c4 = c * c * c * c;
    return {a4 * a - real(6) * b4 * b + real(15) * c4 * c, real(-5) * a4 + real(30) * b4 - real(75) * c4};
  }
};

/// Gaussian (Gingold & Monaghan 1977), scheme.md §6.2: f = e^{−q²} truncated at q = 3, κ = 3, σ_1 = 1/√π,
/// σ_2 = 1/π (not renormalised: loses 2.2e-5 of the mass in 1-D, 1.2e-4 in 2-D).
struct gaussian : radial_kernel<gaussian> {
  static constexpr std::string_view name = "gaussian";               ///< name used in case files
  static constexpr real support = 3;                                 ///< support factor κ (radius κh)
  static constexpr real sigma_1 = std::numbers::inv_sqrtpi_v<real>;  ///< σ_1 = 1/√π
  static constexpr real sigma_2 = std::numbers::inv_pi_v<real>;      ///< σ_2 = 1/π

  /// f(q) and f'(q) of §6.2, both 0 for q ≥ 3.
  template <class T>
  SWSPH_SIMD_INLINE static shape_value_t<T> shape(T q, int /*dim*/) {
    using std::exp;
    const T e = engine::select(q < T(support), exp(-q * q), T(0));
    return {e, real(-2) * q * e};
  }
};

/// Super-Gaussian (Monaghan 1992), scheme.md §6.2: f = (d/2 + 1 − q²) e^{−q²} truncated at q = 3, κ = 3,
/// σ_1 = 1/√π, σ_2 = 1/π. Negative for q > √(d/2+1); truncation adds 1.9e-4 (1-D) / 9.9e-4 (2-D) of mass.
struct super_gaussian : radial_kernel<super_gaussian> {
  static constexpr std::string_view name = "super_gaussian";         ///< name used in case files
  static constexpr real support = 3;                                 ///< support factor κ (radius κh)
  static constexpr real sigma_1 = std::numbers::inv_sqrtpi_v<real>;  ///< σ_1 = 1/√π
  static constexpr real sigma_2 = std::numbers::inv_pi_v<real>;      ///< σ_2 = 1/π

  /// f(q) and f'(q) = −2q e^{−q²}(d/2 + 2 − q²) of §6.2, both 0 for q ≥ 3; depends on `dim`.
  template <class T>
  SWSPH_SIMD_INLINE static shape_value_t<T> shape(T q, int dim) {
    using std::exp;
    const T e = engine::select(q < T(support), exp(-q * q), T(0));
    const T c = real(0.5) * real(dim) + real(1) - q * q;
    return {c * e, real(-2) * q * e * (c + real(1))};
  }
};

/// Lucy's bell-shaped kernel (Lucy 1977), scheme.md §6.2: f = (1+3q)(1−q)³ for q ≤ 1, κ = 1, σ_1 = 5/4,
/// σ_2 = 5/π. Use h_Lucy ≈ 2 h_cubic for a comparable neighbour count (§6.2 (v)).
struct bell : radial_kernel<bell> {
  static constexpr std::string_view name = "bell";  ///< name used in case files
  static constexpr real support = 1;                ///< support factor κ (radius κh)
  static constexpr real sigma_1 = real(5) / 4;      ///< σ_1
  static constexpr real sigma_2 = 5 / detail::pi;   ///< σ_2

  /// f(q) and f'(q) = −12q(1−q)² of §6.2.
  template <class T>
  SWSPH_SIMD_INLINE static constexpr shape_value_t<T> shape(T q, int /*dim*/) {
    const T a = detail::tp(1, q);
    return {(real(1) + real(3) * q) * a * a * a, real(-12) * q * a * a};
  }
};

/// Run-time kernel selector (case-file option); `with_kernel` turns it back into a kernel type.
enum class kernel_kind {
  cubic_spline,
  quadratic,
  quartic_spline,
  quintic_spline,
  gaussian,
  super_gaussian,
  bell
};

/// Every kernel kind, in declaration order (for loops over all kernels, tests, `--help` text).
inline constexpr kernel_kind all_kernel_kinds[] = {kernel_kind::cubic_spline,
                                                   kernel_kind::quadratic,
                                                   kernel_kind::quartic_spline,
                                                   kernel_kind::quintic_spline,
                                                   kernel_kind::gaussian,
                                                   kernel_kind::super_gaussian,
                                                   kernel_kind::bell};

/// Calls `f(K{})` with the kernel type `K` selected by `k`, so a generic neighbour loop written as a lambda
/// is instantiated once per kernel and the hot loop has no virtual call. Throws std::invalid_argument for
/// a value outside the enumeration.
template <class F>
constexpr decltype(auto) with_kernel(kernel_kind k, F&& f) {
  switch (k) {
    case kernel_kind::cubic_spline:
      return static_cast<F&&>(f)(cubic_spline{});
    case kernel_kind::quadratic:
      return static_cast<F&&>(f)(quadratic{});
    case kernel_kind::quartic_spline:
      return static_cast<F&&>(f)(quartic_spline{});
    case kernel_kind::quintic_spline:
      return static_cast<F&&>(f)(quintic_spline{});
    case kernel_kind::gaussian:
      return static_cast<F&&>(f)(gaussian{});
    case kernel_kind::super_gaussian:
      return static_cast<F&&>(f)(super_gaussian{});
    case kernel_kind::bell:
      return static_cast<F&&>(f)(bell{});
  }
  throw std::invalid_argument("with_kernel: invalid kernel_kind value");
}

/// The snake_case name of kernel `k` (as written in case files).
constexpr std::string_view kernel_name(kernel_kind k) {
  return with_kernel(k, [](auto kernel) { return decltype(kernel)::name; });
}

/// The support factor κ of kernel `k` (support radius κh).
constexpr real kernel_support(kernel_kind k) {
  return with_kernel(k, [](auto kernel) { return decltype(kernel)::support; });
}

/// The kernel called `name` (one of the names above); throws std::invalid_argument listing the valid
/// names when `name` is unknown.
kernel_kind kernel_from_name(std::string_view name);

}  // namespace swsph::systems
