#pragma once
/// \file segment_index.hpp
/// A spatial index of straight segments (a Boost.Geometry R-tree over their bounding boxes, bulk-loaded): the
/// segments whose boxes meet a query box in O(log n + k). The set-up's polygon checks, inside tests and wall
/// margins use it, so a wall or region of 10⁵ vertices costs O(n log n) rather than a pairwise comparison.

#include <cstddef>
#include <memory>
#include <vector>

#include "systems/setup/geometry/polygon.hpp"

namespace swsph::systems::geometry {

/// A segment from a to b.
struct segment {
  point a, b;
};

class segment_index {
 public:
  segment_index() = default;
  explicit segment_index(const std::vector<segment>& segments);
  /// Indices (ascending) of the segments whose bounding boxes meet `query` (closed boxes: touching counts).
  std::vector<std::size_t> near(const box& query) const;
  /// The segments as given.
  const std::vector<segment>& segments() const { return segments_; }

 private:
  struct impl;
  std::shared_ptr<const impl> impl_;  ///< the R-tree (immutable, shared by copies)
  std::vector<segment> segments_;
};

}  // namespace swsph::systems::geometry
