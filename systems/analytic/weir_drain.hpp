#pragma once
/// \file weir_drain.hpp
/// The quasi-steady reference of a reservoir draining over a frictionless crest (cases/hump_drain, issue 14's
/// depth floor): the flow over the crest is critical, so with H = η − z_c the head of the reservoir surface η
/// over the crest z_c, the crest depth is d_c = (2/3) H and the discharge per unit width q = √g ((2/3) H)^{3/2}
/// (energy H = d + u²/(2g) at the critical depth u² = g d; the ideal broad-crested weir, e.g. Henderson, Open
/// Channel Flow, 1966, §6.2). The reservoir's volume per unit width V(η) = ∫ max(η − b, 0) dx falls by q:
///   dη/dt = −q(η) / W(η),   W(η) = |{x in the reservoir : b(x) < η}|   (its wet length)
/// integrated by the classical Runge-Kutta scheme. For a rectangular reservoir (W constant) the closed form is
/// H(t) = (H0^{-1/2} + √g (2/3)^{3/2} t / (2W))^{-2}. Quasi-steady: valid once the reservoir's seiche after the
/// release has died down (a few crossings 2L/√(g d)), and while H ≪ the reservoir's depth.
/// Always double precision, like the other references.

#include <vector>

namespace swsph::systems::analytic {

/// The drain of one reservoir: its surface at times 0, dt, 2 dt, ... up to t_end.
class weir_drain {
 public:
  /// bed_x, bed_b: the reservoir's bed sampled at equal spacing (its wet length at η counts the samples below
  /// η); crest: z_c; surface: η at t = 0; g > 0. Throws std::invalid_argument for fewer than two samples,
  /// unequal sizes, a non-positive dt or t_end < 0.
  weir_drain(const std::vector<double>& bed_x, const std::vector<double>& bed_b, double crest, double surface,
             double g, double t_end, double dt = 0.01);
  /// Surface η(t) (linear between the integration steps; the last value beyond t_end).
  double surface(double t) const;
  /// Crest depth (2/3) max(η(t) − z_c, 0).
  double crest_depth(double t) const;
  /// Wet length W(η) of the reservoir (m).
  double wet_length(double eta) const;

 private:
  std::vector<double> bed_;  ///< sampled bed elevations
  double dx_ = 0, crest_ = 0, g_ = 0, dt_ = 0;
  std::vector<double> eta_;  ///< η at k dt
};

}  // namespace swsph::systems::analytic
