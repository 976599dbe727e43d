/// \file shepard_sampler.cpp
/// Binned Shepard sums at points.

#include "systems/output/shepard_sampler.hpp"

#include <cmath>
#include <stdexcept>

namespace swsph::systems {

void shepard_sampler::build(engine::parallel& par, std::span<const real> x, std::span<const real> y,
                            std::span<const real> h, std::span<const real> mass, std::span<const real> density,
                            std::span<const real> depth, std::span<const real> u, std::span<const real> v,
                            kernel_kind kernel, real support, int dim) {
  const std::size_t n = x.size();
  for (const std::size_t len : {y.size(), h.size(), mass.size(), density.size(), depth.size(), u.size(), v.size()})
    if (len != n) throw std::invalid_argument("shepard_sampler: particle spans of different lengths");
  x_ = x;
  y_ = y;
  h_ = h;
  m_ = mass;
  rho_ = density;
  d_ = depth;
  u_ = u;
  v_ = v;
  kernel_ = kernel;
  support_ = support;
  dim_ = dim;
  if (n == 0) return;
  const real h_max = engine::parallel_reduce(
      par, n, real(0), [&](std::size_t j) { return h[j]; }, [](real a, real b) { return std::max(a, b); });
  if (!(h_max > 0) || !std::isfinite(h_max))
    throw std::invalid_argument("shepard_sampler: smoothing lengths must be positive and finite");
  bins_.build(x, y, support * h_max, par, "Shepard sampling");
}

template <class F>
void shepard_sampler::visit(double px, double py, F&& f) const {
  if (x_.empty()) return;
  const double kappa = support_;
  with_kernel(kernel_, [&](auto kern) {
    bins_.for_each_candidate(static_cast<real>(px), static_cast<real>(py), [&](std::uint32_t j) {
      if (!(rho_[j] > 0)) return;
      const double dx = px - static_cast<double>(x_[j]), dy = py - static_cast<double>(y_[j]);
      const double radius = kappa * static_cast<double>(h_[j]);
      const double r2 = dx * dx + dy * dy;
      if (r2 >= radius * radius) return;
      const double w = static_cast<double>(kern.w(static_cast<real>(std::sqrt(r2)), h_[j], dim_)) *
                       static_cast<double>(m_[j]) / static_cast<double>(rho_[j]);
      f(j, w);
    });
  });
}

shepard_sampler::sums shepard_sampler::at(double px, double py) const {
  sums s;
  visit(px, py, [&](std::uint32_t j, double w) {
    s.weight += w;
    s.depth += w * static_cast<double>(d_[j]);
    s.u += w * static_cast<double>(u_[j]);
    s.v += w * static_cast<double>(v_[j]);
  });
  return s;
}

double shepard_sampler::weighted(double px, double py, std::span<const real> values) const {
  if (values.size() != x_.size()) throw std::invalid_argument("shepard_sampler: column of another length");
  double sum = 0;
  visit(px, py, [&](std::uint32_t j, double w) { sum += w * static_cast<double>(values[j]); });
  return sum;
}

}  // namespace swsph::systems
