#pragma once
/// \file decomposition.hpp
/// Which rank owns which part of the plane: a partition of weighted points (particles, weighted by their
/// cost) among the ranks, and the questions a distributed step asks of it — the owner of a point (migration
/// after the integration) and the ranks whose part meets a box (the halo a particle's support reaches).
/// Several ranks partition by recursive coordinate bisection (the engine's own, cuts placed between the points)
/// or, in a build with MPI, by Zoltan's Hilbert space-filling curve (Sandia's load-balancing library); one
/// rank owns everything. The engine knows no physics: the points and weights are the caller's.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/comm.hpp"

namespace swsph::engine {

/// How the plane is cut.
enum class decomposition_method {
  hilbert,    ///< Hilbert space-filling curve, cut into ranges of equal weight (Zoltan HSFC)
  bisection,  ///< recursive coordinate bisection, cuts in gaps between the points (make_bisection)
};

/// Parses "hilbert" / "bisection"; throws std::invalid_argument naming the choices.
decomposition_method decomposition_method_from_name(const std::string& name);
/// The name of a method.
std::string decomposition_method_name(decomposition_method m);

/// A partition of the plane among the ranks of a communicator.
class decomposition {
 public:
  virtual ~decomposition() = default;
  /// Re-partitions the points this rank holds — (x[i], y[i]) with weight w[i] > 0 and a globally unique id[i]
  /// — among all ranks (collective). Returns the rank each point belongs to. The result depends only on the
  /// points of all ranks and their ids, never on the order they are passed in or on timing.
  virtual std::vector<int> partition(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> w, std::span<const std::uint64_t> id) = 0;
  /// Owner of a point under the last partition (any point of the plane, also outside every part's points).
  virtual int owner_of(double x, double y) const = 0;
  /// Ranks whose part meets the box [x0, x1] × [y0, y1] under the last partition, ascending (may include
  /// ranks whose part only comes near the box: a halo may be larger than needed, never smaller).
  virtual std::vector<int> ranks_meeting(double x0, double y0, double x1, double y1) const = 0;
  /// The method.
  virtual decomposition_method method() const = 0;
  /// Partitions made so far.
  virtual std::uint64_t partitions() const = 0;
};

/// Load imbalance over the ranks: max(w_r) / mean(w_r) − 1 for the ranks' local weights w_r (collective;
/// 0 when every rank holds the same weight or the total is 0).
double load_imbalance(communicator& comm, double local_weight);

/// One part owning the whole plane (one rank, or a build without MPI).
std::unique_ptr<decomposition> make_single_part(decomposition_method method);

/// How far a bisection cut may move from the weighted median to lie in a gap between the points, as its excess
/// (the larger side's weight over its share, minus one): to a clean gap (at least half the points' spacing
/// wide, a gap between lattice columns) up to 5 %; to a gap of any width up to 2 %.
inline constexpr double bisection_clean_tolerance = 0.05;
inline constexpr double bisection_tolerance = 0.02;

/// Where recursive bisection cuts points whose coordinates along the cut axis are `c` (ascending, weights `w`)
/// so that those with c < cut hold `fraction` of the weight: at the midpoint of a gap between consecutive
/// distinct coordinates. `spacing` is the points' typical spacing (√(area / points) of their bounding box).
/// The gap of least excess among the clean ones (width ≥ spacing/2) within bisection_clean_tolerance; failing
/// that, among the gaps within bisection_tolerance, the one of least excess of those at least half as wide as
/// the widest of them; failing that, the gap of least excess (the first on ties each time). So on a lattice
/// whose median falls on a column, the cut runs between that column and a neighbour, half a spacing from each,
/// rather than through it. Every point at one coordinate: returns it.
double place_bisection_cut(std::span<const double> c, std::span<const double> w, double fraction, double spacing);

/// Recursive coordinate bisection over `comm` (any rank count): each partition gathers every point on every
/// rank and builds the same tree of cuts there (ranks [lo, hi) split into [lo, mid) and [mid, hi), mid = lo +
/// (hi − lo)/2, their weight in that ratio, across the longer extent of the points), each cut placed by
/// place_bisection_cut. The owners depend only on the set of points (not on which rank holds which, their
/// order or the thread count).
std::unique_ptr<decomposition> make_bisection(communicator& comm, int dim);

/// The decomposition for `comm`: with more than one rank make_bisection, or Zoltan's Hilbert curve over MPI in
/// a build with MPI; one part owning the whole plane on one rank. `dim` is 1 (points on the x axis) or 2.
/// Throws std::runtime_error when Zoltan cannot be set up.
std::unique_ptr<decomposition> make_decomposition(communicator& comm, int dim, decomposition_method method);

}  // namespace swsph::engine
