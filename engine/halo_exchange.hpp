#pragma once
/// \file halo_exchange.hpp
/// The systems a distributed step adds to the pipeline, which know no physics: they move rows between the
/// ranks (engine/row_exchange.hpp) and reduce over them (engine/comm.hpp), and are told the coordinate
/// columns and the reach of the pair passes by whoever assembles the pipeline.
///
///   halo_migrate (phase neighbours, before the search; structural): drops the old halo and migrates every
///     owned row to the owner of its position. Counters migrated_rows, migration_bytes (received).
///   halo_build (phase neighbours, after halo_migrate, before the search; structural): copies to every other
///     rank (every column, or after limit_halo_build the ids and the columns read before the halo_drop) the
///     owned rows within the halo radius R of its part (R = the largest reach, from the reach
///     function, over the rows of all ranks whose reach crosses into another part: crossing_reach), appended there as halo rows (particle_store::owned() / halo_rows()). Counters
///     halo_rows, halo_bytes (received). (A load_balance system, engine/load_balance.hpp, may come first.)
///     The reach may cover only the pairs the search admits; a pass that grows a reach past R within the step
///     (depth_newton's list growth) calls extend_halo, which sends the rows the larger radius adds.
///   halo_refresh (structural, placed by name after the pass whose results halo rows must show): the halo
///     rows overwritten with their owners' current values (the same rows as the build): every column, or,
///     after limit_halo_refreshes, only those the systems since the last halo exchange declare written (the
///     others are still the owners' on every rank); the halo rows whose `watch` column that changed are
///     listed in distributed_run::changed.
///   halo_drop (structural): removes the halo rows, so the time step, integration, commands, wall checks and
///     output see owned rows only.
///   halo_copy (structural, before the systems of a plug-in that runs over MPI, after the integration): copies
///     the rows of the last build again, the same rows to the same ranks in the same order, so the halo rows
///     stand where the lists of the last search expect them, with their owners' current values (positions
///     after the drift); a second halo_drop (halo_drop_plugins) follows those systems. refresh_halo_column
///     refreshes one column of those rows (a plug-in's sub-steps).
///   global_timestep (phase timestep, after the CFL system): the clock's Δt becomes the smallest over the
///     ranks (every rank then lands on the same times).
/// Between halo_build and halo_drop no other system may change the set structurally (the store refuses).

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/comm.hpp"
#include "engine/decomposition.hpp"
#include "engine/pipeline.hpp"
#include "engine/real.hpp"
#include "engine/row_exchange.hpp"
#include "engine/system.hpp"

namespace swsph::engine {

/// Name of the world resource holding the distributed_run.
inline constexpr std::string_view distributed_resource = "engine/distributed";

/// A run over several ranks: the ranks, the partition of the plane and the halo as last built.
struct distributed_run {
  communicator* comm = nullptr;              ///< the ranks (not owned)
  std::unique_ptr<decomposition> parts;      ///< the partition (cuts kept from the set-up)
  /// Owned rows copied to each rank by the last build and its extensions (extend_halo), in that order.
  std::vector<std::vector<std::uint32_t>> halo_rows_to;
  /// The same rows exchange by exchange: [0] the build's, then each extension's (each list ascending); the
  /// halo rows stand here in that order, each exchange's in source-rank order (halo_copy, refresh_halo_column).
  std::vector<std::vector<std::vector<std::uint32_t>>> halo_layers;
  /// The columns the last build and its extensions sent with the ids (nullopt: every column; the others hold
  /// value-initialised values in the halo rows: limit_halo_build).
  std::optional<std::vector<std::string>> halo_columns;
  double halo_radius = 0;                    ///< R of the last build, or of its last extension
  std::uint64_t halo_extensions = 0;         ///< extend_halo calls that widened the halo, over the run
  /// The partition's answers per lattice cell, kept between steps (engine/partition_cells.hpp): for the halo
  /// radius (halo_build, halo_migrate) and for the reach (halo_build's crossing_reach).
  partition_cells halo_cells, reach_cells;
  partition_cells kept_cells;  ///< for the checks of a kept halo (radius T), halo_build
  /// The halo kept between steps (a halo_build with a margin, see there): the rows of the last full build were
  /// chosen for `radius` around the positions the owned rows had then; while that still covers every row the
  /// step's halo needs, the next builds send the same rows again with their current values, and halo_migrate
  /// asks the owner only of the rows near the cuts. Dropped by any change of the owned rows other than a
  /// reordering (migration, splitting, merging, open boundaries, a rebalance), a new partition and extend_halo.
  struct kept_halo {
    bool valid = false;
    double radius = 0;                      ///< R_b, the radius the rows were chosen for
    double inner = 0;                       ///< T, the radius they must still cover (between R and R_b)
    std::uint64_t partitions = 0;           ///< decomposition::partitions() then
    std::vector<particle_id_t> ids;         ///< the owned rows' ids, row by row, that x, y and sent are for
    std::vector<double> x, y;               ///< their positions when the rows were chosen
    std::vector<std::uint8_t> sent;         ///< per row: copied to no other rank (0), to some (1), to all (2)
  } kept;
  std::uint64_t halo_rebuilds = 0;           ///< halo_build calls that chose the rows, over the run
  std::uint64_t halo_kept_steps = 0;         ///< halo_build calls that sent the kept rows again
  std::vector<std::uint32_t> changed;        ///< halo rows whose watched column the last refresh changed
  std::size_t owned_at_build = 0;            ///< owned rows when the last build copied its halo
  exchange_stats migration, halo, refresh;   ///< what the last migration / build / refresh moved
  exchange_stats rebalance;                  ///< what the last rebalance moved (engine/load_balance.hpp)
  /// Whether halo_build keeps the ids of the owned rows (build_ids: the rows the search's lists index), for a
  /// load balance weighing by neighbours.
  bool keep_build_ids = false;
  std::vector<std::uint64_t> build_ids;      ///< ids of the owned rows at the last build (when kept)
  /// One repartition: the step, the imbalance measured before it and the one the new cuts give, the rows moved
  /// (over every rank).
  struct rebalance_record {
    std::uint64_t step = 0;
    double before = 0, after = 0;
    std::uint64_t rows = 0;
  };
  /// The load balance's checks so far (the same on every rank).
  struct balance_log {
    std::uint64_t checks = 0;        ///< imbalance measurements
    double max_imbalance = 0;        ///< the largest measured
    double last_imbalance = 0;       ///< the last measured (after the rebalance, when one followed)
    std::vector<rebalance_record> records;  ///< every rebalance, in step order
  } balance;
};

/// Migrates the rows of one set to their owners (see the file comment). While the halo is kept (halo_build),
/// only the rows sent to another rank, or moved farther than the kept radius, can have left this rank's part,
/// and only their owners are asked.
class halo_migrate final : public system {
 public:
  /// `x`, `y`: the coordinate columns of `set`.
  halo_migrate(std::string set, std::string x, std::string y)
      : set_(std::move(set)), x_(std::move(x)), y_(std::move(y)) {}
  std::string name() const override { return "halo_migrate"; }
  engine::phase phase() const override { return engine::phase::neighbours; }
  timing_group group() const override { return timing_group::search; }
  void declare(access& a) const override;
  void run(step_context& ctx) override;

 private:
  std::string set_, x_, y_;
  std::vector<double> px_, py_;
  std::vector<int> owner_, near_owner_;
  std::vector<std::uint32_t> near_;
};

/// Builds the halo of one set (see the file comment).
///
/// With a margin m > 0 (halo_build::keep_with, mpi.halo_margin) a full build chooses the rows within
/// R_b = (1 + m)·R of another part (R the crossing reach over the ranks) and sets T = (1 + m/2)·R. The next
/// builds send the same rows again, with their current values and without choosing them, while they still hold
/// a halo of radius T that bounds the crossing reach: every rank holds the rows of that build (in the same or
/// another order: a cell sort), under the same partition; U, the largest reach of the rows sent anywhere (over
/// the ranks), is at most T; and every row not sent to every other rank, d_i its largest coordinate
/// displacement since it was chosen, meets with its box of half-width max(T, reach_i) only parts it was sent
/// to: granted where d_i + max(T, reach_i) ≤ R_b (the box lies in the one it had when chosen, which met only
/// those), asked of the partition otherwise (halo_of_owned for T, with cells of its own). Every row within T of
/// part r is then sent to r, and no row sent nowhere crosses, so the crossing reach is at most U ≤ T: the halo
/// is a superset of the one a full build gives, and the answer the same bits (the pair passes list only the
/// pairs within their support, sorted by id). Otherwise every rank chooses the rows again. Counter halo_kept
/// (1 in a step that kept them).
class halo_build final : public system {
 public:
  /// The reach (support radius of a pair pass) of each owned row, written to the vector (resized to the owned
  /// rows); the build takes the largest that crosses into another part, over the ranks.
  using reach_function = std::function<void(step_context&, std::vector<double>&)>;
  /// `x`, `y`: the coordinate columns of `set`; `reach_columns`: the columns `reach` reads (declared reads).
  halo_build(std::string set, std::string x, std::string y, std::vector<std::string> reach_columns,
             reach_function reach);
  std::string name() const override { return "halo_build"; }
  /// The set it builds the halo of.
  const std::string& set() const { return set_; }
  engine::phase phase() const override { return engine::phase::neighbours; }
  timing_group group() const override { return timing_group::search; }
  void declare(access& a) const override;
  void run(step_context& ctx) override;
  std::string detail() const override;
  /// Sends only the ids and these columns (those the set lacks are left out), or every column (nullopt, the
  /// default); the extensions of the build (extend_halo) send the same.
  void limit_to(std::optional<std::vector<std::string>> columns) { columns_ = std::move(columns); }
  /// The columns it sends (nullopt: every column).
  const std::optional<std::vector<std::string>>& columns() const { return columns_; }
  /// Keeps the halo between steps with margin `m` (see above; 0, the default: a full build every step).
  void keep_with(double m) { margin_ = m; }

 private:
  std::string set_, x_, y_;
  std::vector<std::string> reach_columns_;
  reach_function reach_;
  std::optional<std::vector<std::string>> columns_;
  double margin_ = 0;
  std::vector<double> px_, py_, reach_of_;
  std::vector<std::uint32_t> check_rows_;
  std::vector<double> check_x_, check_y_;
  std::vector<std::vector<std::uint32_t>> check_to_;
  /// Whether the kept rows still hold here (see above); `widest`: the largest reach of the rows sent anywhere.
  bool kept_rows_hold(distributed_run& run, double& widest);
};

/// Makes run.kept follow the owned rows of `s`: true when they hold the same ids row by row, or the same ids
/// in another order (the state and run.halo_rows_to are then carried to the new rows, each list ascending
/// again); false (and the state dropped) otherwise, or when the partition changed or nothing is kept.
bool follow_kept_halo(distributed_run& run, const particle_store& s);

/// Refreshes the halo rows of one set with their owners' values.
class halo_refresh final : public system {
 public:
  /// `name`: unique in the pipeline (e.g. halo_refresh_depth); `p`: its phase (with the recipe order, after
  /// the pass whose results it spreads).
  /// `watch`: a real column whose changed halo rows are listed (empty: none).
  halo_refresh(std::string name, std::string set, engine::phase p, std::string watch = {})
      : name_(std::move(name)), set_(std::move(set)), watch_(std::move(watch)), phase_(p) {}
  std::string name() const override { return name_; }
  engine::phase phase() const override { return phase_; }
  std::string detail() const override;
  void declare(access& a) const override;
  void run(step_context& ctx) override;
  /// The set it refreshes.
  const std::string& set() const { return set_; }
  /// Refreshes only the ids and these columns (those the set lacks are left out), or every column (nullopt,
  /// the default).
  void limit_to(std::optional<std::vector<std::string>> columns) { columns_ = std::move(columns); }
  /// The columns it refreshes (nullopt: every column).
  const std::optional<std::vector<std::string>>& columns() const { return columns_; }

 private:
  std::string name_, set_, watch_;
  engine::phase phase_;
  std::optional<std::vector<std::string>> columns_;
  std::vector<std::string> present_;
  std::vector<real> before_;
};

/// Limits every halo_refresh of `set` in the built pipeline `p` to the columns of `set` written (declared
/// writes) by the systems between the last halo exchange before it in the serial order (halo_build,
/// halo_copy or another halo_refresh) and itself: the other columns of the halo rows still hold their owners'
/// values on every rank. A structural system of the set between them (other than one that only appends halo
/// rows, access::appends_halo), or no exchange before it, leaves it refreshing every column.
void limit_halo_refreshes(pipeline& p, std::string_view set);

/// Limits the halo_build of `set` in the built step pipeline `p` to the columns of `set` that the systems
/// between it and the next halo_drop of `set` declare read or written, in the serial order and on into the next
/// step (a step's halo is read by the next step's forces): no other column of a halo row is looked at before
/// the rows are dropped, so the build sends only the ids and those (halo_copy, for the plug-ins after the drop,
/// still copies every column). A structural system of the set in between (other than a halo_refresh, or one
/// that only appends halo rows, access::appends_halo), or no halo_drop, leaves it sending every column. Not for
/// a pipeline whose halo another pipeline's systems read (an initialisation pass before the steps).
void limit_halo_build(pipeline& p, std::string_view set);

/// Removes the halo rows of one set.
class halo_drop final : public system {
 public:
  /// `p`: its phase (before the first system that must see owned rows only); `name`: unique in the pipeline.
  halo_drop(std::string set, engine::phase p, std::string name = "halo_drop")
      : set_(std::move(set)), name_(std::move(name)), phase_(p) {}
  std::string name() const override { return name_; }
  /// The set it drops the halo of.
  const std::string& set() const { return set_; }
  engine::phase phase() const override { return phase_; }
  void declare(access& a) const override;
  void run(step_context& ctx) override;

 private:
  std::string set_, name_;
  engine::phase phase_;
};

/// Copies the rows of the last halo build again (see the file comment). Throws std::logic_error if the set
/// holds halo rows or its owned rows changed in number since the build.
class halo_copy final : public system {
 public:
  halo_copy(std::string set, engine::phase p) : set_(std::move(set)), phase_(p) {}
  std::string name() const override { return "halo_copy"; }
  /// The set it copies the halo of.
  const std::string& set() const { return set_; }
  engine::phase phase() const override { return phase_; }
  void declare(access& a) const override;
  void run(step_context& ctx) override;

 private:
  std::string set_;
  engine::phase phase_;
};

/// Grows the halo of the last build to radius `radius` (collective: the largest over the ranks is taken;
/// nothing happens when it is not above run.halo_radius): every owned row of `s` within it of another rank's
/// part that the build did not send there is sent now and appended there as more halo rows, behind those
/// already here (no row moves, so lists that index rows stay valid). `x`, `y`: the coordinate columns of `s`.
/// Returns the halo rows appended here, ascending. For a pass whose reach outgrew the build's within a step.
std::vector<std::uint32_t> extend_halo(distributed_run& run, particle_store& s, std::string_view x,
                                       std::string_view y, double radius);

/// Overwrites the halo rows' values of one column (the rows after the first `owned`) with their owners' (the
/// rows of the last build, in its order; collective). For a column a non-structural system writes.
void refresh_halo_column(const distributed_run& run, std::span<real> column, std::size_t owned);

/// The smallest time step over the ranks.
class global_timestep final : public system {
 public:
  std::string name() const override { return "global_timestep"; }
  engine::phase phase() const override { return engine::phase::timestep; }
  void declare(access& a) const override;
  void run(step_context& ctx) override;
};

}  // namespace swsph::engine
