/// \file segment_index.cpp
/// The segment R-tree (Boost.Geometry's rtree, R*-tree split, packed by its bulk-loading constructor).

#include "systems/setup/geometry/segment_index.hpp"

#include <algorithm>
#include <iterator>
#include <utility>
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/index/rtree.hpp>
#pragma GCC diagnostic pop

namespace swsph::systems::geometry {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using bg_point = bg::model::d2::point_xy<double>;
using bg_box = bg::model::box<bg_point>;
using entry = std::pair<bg_box, std::size_t>;

struct segment_index::impl {
  bgi::rtree<entry, bgi::rstar<16>> tree;
};

segment_index::segment_index(const std::vector<segment>& segments) : segments_(segments) {
  std::vector<entry> entries;
  entries.reserve(segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto& s = segments[k];
    entries.emplace_back(bg_box(bg_point(std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)),
                                bg_point(std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y))),
                         k);
  }
  impl_ = std::make_shared<const impl>(impl{{entries.begin(), entries.end()}});  // bulk loading (packing)
}

std::vector<std::size_t> segment_index::near(const box& q) const {
  std::vector<std::size_t> out;
  if (!impl_) return out;
  std::vector<entry> hits;
  impl_->tree.query(bgi::intersects(bg_box(bg_point(q.x_min, q.y_min), bg_point(q.x_max, q.y_max))),
                    std::back_inserter(hits));
  out.reserve(hits.size());
  for (const auto& h : hits) out.push_back(h.second);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace swsph::systems::geometry
