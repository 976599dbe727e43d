/// \file kernels.cpp
/// Name lookup for the run-time kernel selection of scheme.md §6 (the kernels themselves are header-only).

#include "systems/kernels/kernels.hpp"

#include <string>

namespace swsph::systems {

kernel_kind kernel_from_name(std::string_view name) {
  for (const kernel_kind k : all_kernel_kinds) {
    if (kernel_name(k) == name) return k;
  }
  std::string message = "unknown kernel '" + std::string(name) + "'; valid names are:";
  for (const kernel_kind k : all_kernel_kinds) {
    message += ' ';
    message += kernel_name(k);
  }
  throw std::invalid_argument(message);
}

}  // namespace swsph::systems
