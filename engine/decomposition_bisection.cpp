/// \file decomposition_bisection.cpp
/// Recursive coordinate bisection with its cuts placed in gaps between the points' coordinates. Every rank
/// gathers every point (x, y, weight), sorts them the same way and builds the same tree of cuts, so the
/// partition depends only on the set of points, not on which rank holds which point, their order, the thread
/// count or timing. Each cut balances the weight as RCB does (Berger and Bokhari 1987), but is moved from the
/// weighted median to the nearest wide gap within a small imbalance (place_bisection_cut): on a lattice it runs
/// between two columns, never through one, so no point lies on a cut and moves across it by round-off.
/// The cost: each partition (the set-up and each rebalance) gathers 24 B per point on every rank.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "engine/decomposition.hpp"

namespace swsph::engine {

double place_bisection_cut(std::span<const double> c, std::span<const double> w, double fraction, double spacing) {
  const std::size_t n = c.size();
  if (n == 0) return 0.0;
  double total = 0;
  for (const double v : w) total += v;
  const double share = fraction * total, rest = total - share;
  // The excess of a cut leaving `left` of the weight on the left: the larger side over its share, minus one.
  auto excess = [&](double left) {
    const double a = share > 0 ? left / share : (left > 0 ? 2.0 : 1.0);
    const double b = rest > 0 ? (total - left) / rest : (total - left > 0 ? 2.0 : 1.0);
    return std::max(a, b) - 1;
  };
  // The gaps between consecutive distinct coordinates (after point i), their width and excess.
  std::vector<std::size_t> gap;
  std::vector<double> width, over;
  double left = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    left += w[i];
    if (c[i] < c[i + 1]) {
      gap.push_back(i);
      width.push_back(c[i + 1] - c[i]);
      over.push_back(excess(left));
    }
  }
  if (gap.empty()) return c[0];  // every point at one coordinate: all on one side
  // The gap of least excess among those with excess <= tol and width >= min_width (gap.size() if none).
  auto least = [&](double tol, double min_width) {
    std::size_t best = gap.size();
    for (std::size_t k = 0; k < gap.size(); ++k)
      if (over[k] <= tol && width[k] >= min_width && (best == gap.size() || over[k] < over[best])) best = k;
    return best;
  };
  std::size_t best = spacing > 0 ? least(bisection_clean_tolerance, 0.5 * spacing) : gap.size();
  if (best == gap.size()) {
    double widest = -1;
    for (std::size_t k = 0; k < gap.size(); ++k)
      if (over[k] <= bisection_tolerance) widest = std::max(widest, width[k]);
    best = widest >= 0 ? least(bisection_tolerance, 0.5 * widest) : least(INFINITY, 0);
  }
  const double lo = c[gap[best]], hi = c[gap[best] + 1];
  const double mid = 0.5 * lo + 0.5 * hi;
  return mid > lo ? mid : hi;  // lo < cut <= hi: the points up to lo lie left (coordinate < cut)
}

namespace {

/// A node of the tree of cuts: a leaf names its rank; an inner node sends coordinate < value left.
struct cut_node {
  int rank = -1;  // >= 0 for a leaf
  int axis = 0;
  double value = 0;
  int left = -1, right = -1;
};

class bisection_decomposition final : public decomposition {
 public:
  bisection_decomposition(communicator& comm, int dim) : comm_(comm), dim_(dim) {}

  std::vector<int> partition(std::span<const double> x, std::span<const double> y, std::span<const double> w,
                             std::span<const std::uint64_t> id) override {
    if (x.size() != id.size() || w.size() != id.size() || (dim_ == 2 && y.size() != id.size()))
      throw std::invalid_argument("decomposition::partition: columns of different lengths");
    // Every point on every rank: (x, y, w) triples.
    std::vector<double> mine(3 * x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      mine[3 * i] = x[i];
      mine[3 * i + 1] = dim_ == 2 ? y[i] : 0.0;
      mine[3 * i + 2] = w[i];
    }
    const auto all = comm_.all_gather_bytes(
        std::string_view(reinterpret_cast<const char*>(mine.data()), mine.size() * sizeof(double)));
    pts_.clear();
    for (const auto& b : all) {
      const std::size_t at = pts_.size();
      pts_.resize(at + b.size() / sizeof(double));
      std::memcpy(pts_.data() + at, b.data(), b.size());
    }
    std::vector<std::uint32_t> idx(pts_.size() / 3);
    std::iota(idx.begin(), idx.end(), 0u);
    nodes_.clear();
    build(idx, 0, comm_.size());
    pts_ = {};
    std::vector<int> owner(id.size());
    for (std::size_t i = 0; i < id.size(); ++i) owner[i] = owner_of(x[i], dim_ == 2 ? y[i] : 0.0);
    ++partitions_;
    return owner;
  }

  int owner_of(double x, double y) const override {
    if (nodes_.empty()) throw std::runtime_error("decomposition: owner asked before any partition");
    int k = 0;
    while (nodes_[static_cast<std::size_t>(k)].rank < 0) {
      const auto& n = nodes_[static_cast<std::size_t>(k)];
      k = (n.axis == 0 ? x : y) < n.value ? n.left : n.right;
    }
    return nodes_[static_cast<std::size_t>(k)].rank;
  }

  std::vector<int> ranks_meeting(double x0, double y0, double x1, double y1) const override {
    if (nodes_.empty()) throw std::runtime_error("decomposition: box asked before any partition");
    std::vector<int> out;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const auto& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (n.rank >= 0) {
        out.push_back(n.rank);
        continue;
      }
      const double lo = n.axis == 0 ? x0 : y0, hi = n.axis == 0 ? x1 : y1;
      if (hi >= n.value) stack[top++] = n.right;
      if (lo <= n.value) stack[top++] = n.left;
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  decomposition_method method() const override { return decomposition_method::bisection; }
  std::uint64_t partitions() const override { return partitions_; }

 private:
  /// Builds the subtree giving ranks [lo, hi) the points idx; returns its node.
  int build(std::vector<std::uint32_t>& idx, int lo, int hi) {
    const int me = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    if (hi - lo == 1) {
      nodes_[static_cast<std::size_t>(me)].rank = lo;
      return me;
    }
    const int mid = lo + (hi - lo) / 2;
    // The axis of the points' longer extent (x on ties and in 1-D), and their typical spacing: the square
    // root of the bounding box's area per point (its length per point for points on a line).
    int axis = 0;
    double spacing = 0;
    if (!idx.empty()) {
      double x0 = pts_[3 * idx[0]], x1 = x0, y0 = pts_[3 * idx[0] + 1], y1 = y0;
      for (const auto i : idx) {
        x0 = std::min(x0, pts_[3 * i]), x1 = std::max(x1, pts_[3 * i]);
        y0 = std::min(y0, pts_[3 * i + 1]), y1 = std::max(y1, pts_[3 * i + 1]);
      }
      const double ex = x1 - x0, ey = dim_ == 2 ? y1 - y0 : 0.0, np = static_cast<double>(idx.size());
      if (ey > ex) axis = 1;
      spacing = ex > 0 && ey > 0 ? std::sqrt(ex * ey / np) : std::max(ex, ey) / np;
    }
    // One order of the points whoever holds them: by the axis, then the other coordinate, then the weight.
    const int other = 1 - axis;
    std::sort(idx.begin(), idx.end(), [&](std::uint32_t a, std::uint32_t b) {
      const double* p = &pts_[3 * a];
      const double* q = &pts_[3 * b];
      if (p[axis] != q[axis]) return p[axis] < q[axis];
      if (p[other] != q[other]) return p[other] < q[other];
      return p[2] < q[2];
    });
    std::vector<double> c(idx.size()), w(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) c[k] = pts_[3 * idx[k] + axis], w[k] = pts_[3 * idx[k] + 2];
    const double value = place_bisection_cut(c, w, static_cast<double>(mid - lo) / (hi - lo), spacing);
    const auto split = static_cast<std::size_t>(std::lower_bound(c.begin(), c.end(), value) - c.begin());
    std::vector<std::uint32_t> left(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(split));
    std::vector<std::uint32_t> right(idx.begin() + static_cast<std::ptrdiff_t>(split), idx.end());
    idx = {};
    const int l = build(left, lo, mid);
    const int r = build(right, mid, hi);
    auto& n = nodes_[static_cast<std::size_t>(me)];
    n.axis = axis;
    n.value = value;
    n.left = l;
    n.right = r;
    return me;
  }

  communicator& comm_;
  int dim_;
  std::vector<double> pts_;  // while partitioning: every point's (x, y, w)
  std::vector<cut_node> nodes_;
  std::uint64_t partitions_ = 0;
};

}  // namespace

std::unique_ptr<decomposition> make_bisection(communicator& comm, int dim) {
  if (dim != 1 && dim != 2) throw std::invalid_argument("decomposition: dimension must be 1 or 2");
  return std::make_unique<bisection_decomposition>(comm, dim);
}

}  // namespace swsph::engine
