#pragma once
/// \file real.hpp
/// The one floating-point type of every hot loop, chosen at build time (CMake option SWSPH_REAL).

namespace swsph {

#if defined(SWSPH_REAL_FLOAT)
/// Scalar type of particle columns and neighbour passes (float build).
using real = float;
#else
/// Scalar type of particle columns and neighbour passes (double build, the default).
using real = double;
#endif

/// Name of the build's real type, for `swsph info` and benchmark reports.
inline constexpr const char* real_name = sizeof(real) == 4 ? "float" : "double";

}  // namespace swsph
