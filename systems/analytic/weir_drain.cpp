/// \file weir_drain.cpp
/// The quasi-steady weir drain (weir_drain.hpp).

#include "systems/analytic/weir_drain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swsph::systems::analytic {

weir_drain::weir_drain(const std::vector<double>& bed_x, const std::vector<double>& bed_b, double crest,
                       double surface, double g, double t_end, double dt)
    : bed_(bed_b), crest_(crest), g_(g), dt_(dt) {
  if (bed_x.size() < 2 || bed_x.size() != bed_b.size())
    throw std::invalid_argument("weir_drain: at least two bed samples, as many elevations as positions");
  if (!(dt > 0) || !(t_end >= 0) || !(g > 0)) throw std::invalid_argument("weir_drain: dt > 0, t_end >= 0, g > 0");
  dx_ = (bed_x.back() - bed_x.front()) / static_cast<double>(bed_x.size() - 1);
  // dη/dt = −√g ((2/3) H)^{3/2} / W(η); W > 0 while the water stands above the crest, which lies in the reservoir's
  // bed or at its end (W ≥ one sample), so the rate is finite.
  auto rate = [&](double eta) {
    const double H = std::max(eta - crest_, 0.0);
    const double w = std::max(wet_length(eta), dx_);
    return -std::sqrt(g_) * std::pow(2.0 / 3.0 * H, 1.5) / w;
  };
  const auto steps = static_cast<std::size_t>(std::ceil(t_end / dt));
  eta_.reserve(steps + 1);
  double eta = surface;
  eta_.push_back(eta);
  for (std::size_t k = 0; k < steps; ++k) {
    const double k1 = rate(eta), k2 = rate(eta + 0.5 * dt * k1), k3 = rate(eta + 0.5 * dt * k2),
                 k4 = rate(eta + dt * k3);
    eta = std::max(eta + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), std::min(eta, crest_));
    eta_.push_back(eta);
  }
}

double weir_drain::wet_length(double eta) const {
  const auto n = std::count_if(bed_.begin(), bed_.end(), [eta](double b) { return b < eta; });
  return static_cast<double>(n) * dx_;
}

double weir_drain::surface(double t) const {
  if (!(t > 0)) return eta_.front();
  const double s = t / dt_;
  const auto k = static_cast<std::size_t>(s);
  if (k + 1 >= eta_.size()) return eta_.back();
  const double w = s - static_cast<double>(k);
  return (1 - w) * eta_[k] + w * eta_[k + 1];
}

double weir_drain::crest_depth(double t) const { return 2.0 / 3.0 * std::max(surface(t) - crest_, 0.0); }

}  // namespace swsph::systems::analytic
