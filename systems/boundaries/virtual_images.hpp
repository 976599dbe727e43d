#pragma once
/// \file virtual_images.hpp
/// Mirror images of a fluid particle in the modified virtual boundary particles (MVBP) of the seed's §2.4
/// (scheme.md §15), as a stateless evaluator used by every pass that sees walls (density, α, forces,
/// continuity rate, wall time-step limit). Each virtual particle v near fluid particle i yields two images:
///   s = x_i − x_v (rescaled to 0.2Δv if shorter), ℓ = Δv·h_i/h0_i, λ_c = ℓ / max(ℓ, s_c n_c) per component,
///   x⁽¹⁾ = x_v − λ∘s,  x⁽²⁾ = x_v − 3λ∘s   (the code's 4x_v − 3x_i; the seed's "4x_v − x_i" is a typo),
///   mass m_ref·2c_h·Δv/h_i (2c_h = 2.4 for the calibrated c_h = 1.2, so an image carries the mass of an area
///   2Δv × Δ), depth d_i, velocity: tangential part of u_i kept (free slip), normal part u_n(1 − r_ik/|s|)
///   (−u_n and −3u_n unclamped: a linear extrapolation vanishing on the wall).
/// In 1-D a wall is one virtual particle with normal ±1 and Δv = Δ/2, which gives exactly the mirrors of
/// the first two particle rows with mass m.

#include <cmath>

#include "engine/access.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/step_context.hpp"
#include "engine/real.hpp"

namespace swsph::systems {

/// One mirror image.
struct mirror_image {
  real x, y;  ///< position
  real u, v;  ///< velocity
  real mass;  ///< mass m^M
};

/// The virtual particle columns images are built from.
struct virtual_view {
  std::span<const real> x, y, nx, ny, spacing;  ///< positions, inward normals, Δv
};

/// Declares the reads of the virtual columns images need (and the fluid-virtual list).
void declare_virtual_reads(engine::access& a);
/// The virtual columns, read through the context (which checks the declaration).
virtual_view read_virtual(engine::step_context& ctx);

/// The fluid particle whose images are wanted.
struct image_source {
  real x, y, u, v;  ///< position and velocity
  real h, h0;       ///< smoothing length and its reference
  real mass_ref;    ///< reference mass
};

/// Calls f(image) for both images of `p` in every virtual neighbour of fluid particle `i`.
template <class F>
inline void for_each_image(const virtual_view& vv, const engine::neighbour_list& nl, std::size_t i,
                           const image_source& p, real mass_factor, F&& f) {
  for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
    const std::uint32_t v = nl.index[k];
    const real dv = vv.spacing[v], nx = vv.nx[v], ny = vv.ny[v];
    real sx = p.x - vv.x[v], sy = p.y - vv.y[v];
    real len = std::sqrt(sx * sx + sy * sy);
    const real smin = real(0.2) * dv;
    if (len < smin) {
      if (len > 0) {
        sx *= smin / len;
        sy *= smin / len;
      } else {
        sx = smin * nx;
        sy = smin * ny;
      }
      len = smin;
    }
    const real ell = dv * p.h / p.h0;
    const real lx = ell / std::max(ell, sx * nx), ly = ell / std::max(ell, sy * ny);
    const real un = p.u * nx + p.v * ny;
    const real tu = p.u - un * nx, tv = p.v - un * ny;
    const real m = p.mass_ref * mass_factor * dv / p.h;
    for (real layer : {real(1), real(3)}) {
      mirror_image im;
      im.x = vv.x[v] - layer * lx * sx;
      im.y = vv.y[v] - layer * ly * sy;
      const real dx = p.x - im.x, dy = p.y - im.y;
      const real fac = un * (1 - std::sqrt(dx * dx + dy * dy) / len);
      im.u = tu + fac * nx;
      im.v = tv + fac * ny;
      im.mass = m;
      f(im);
    }
  }
}

}  // namespace swsph::systems
