#pragma once
/// \file correction.hpp
/// Inversion of the SPH correction matrix M (scheme.md §8.2, §10): L = M⁻¹ when |det M| > 1e-6, otherwise
/// the identity (too few neighbours to correct). M is dimensionless (≈ I in a full neighbourhood), so the
/// threshold is scale-free. In 1-D only M_xx exists: L = diag(1/M_xx, 1).

#include <cmath>

#include "components/shallow_water.hpp"

namespace swsph::systems {

/// L = M⁻¹ with the fallbacks above.
inline components::matrix2 invert_correction(const components::matrix2& M, int dim) {
  components::matrix2 L = components::matrix2::Identity();
  if (dim == 1) {
    if (std::abs(M(0, 0)) > real(1e-6)) L(0, 0) = 1 / M(0, 0);
    return L;
  }
  const real det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  if (std::abs(det) > real(1e-6)) {
    L(0, 0) = M(1, 1) / det;
    L(0, 1) = -M(0, 1) / det;
    L(1, 0) = -M(1, 0) / det;
    L(1, 1) = M(0, 0) / det;
  }
  return L;
}

}  // namespace swsph::systems
