#pragma once
/// \file component.hpp
/// Components are tag types: a label (used by output, profiler, DOT dump, errors) and a scalar type.

#include <concepts>
#include <string_view>

namespace swsph::engine {

/// A component tag: `struct depth { using type = real; static constexpr std::string_view label = "depth"; };`
template <class C>
concept component_tag = requires {
  typename C::type;
  { C::label } -> std::convertible_to<std::string_view>;
};

}  // namespace swsph::engine
