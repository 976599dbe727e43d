#pragma once
/// \file simulation.hpp
/// A case assembled into a running simulation: particle sets generated, settings resolved, the
/// initialisation pass and the step pipeline built from registered systems, a scheduler and the profiler.
///
/// Step pipeline (phase order, edges derived): [open_boundary_state] → internal_forces → bed_sources →
/// cfl_timestep → leapfrog → [open_boundary_motion → open_boundary_exchange] → apply_commands ‖
/// [particle_splitting → particle_merging] → cell_sort → neighbour_search → bed_interpolation → depth_newton →
/// gradients (bracketed: with open boundaries, splitting, merging), plus the
/// systems of every plug-in the case enables (`plugins = [...]`, appended to the recipe in that order, with
/// their [plugin.<name>] table as parameters). The step pipeline is built from a recipe (registry names and
/// parameters, engine/pipeline_recipe.hpp) that a custom app may edit first (set_step_recipe_editor).
/// Initialisation (scheme.md §5): bed at the particles, depth from the surface (particles with d ≤ 0 are
/// removed: dry start), m = ρ_w d A, then one pass of cell_sort..gradients with D = 0 and Δt = 0, which
/// replaces ρ_w d by the SPH sum and sets h, α, L and the gradients.

#include <csignal>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/comm.hpp"
#include "engine/pipeline.hpp"
#include "engine/pipeline_recipe.hpp"
#include "engine/profiler.hpp"
#include "engine/scheduler.hpp"
#include "engine/system_registry.hpp"
#include "engine/world.hpp"
#include "systems/commands/lost_fluid.hpp"
#include "systems/setup/case_file.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::engine {
struct distributed_run;
}

namespace swsph::systems {

/// Registers the systems a distributed run adds (halo build, refresh and drop, pair completion, global time
/// step; systems/solver/distributed_run.cpp) in `r`.
void register_distributed_systems(engine::system_registry& r);

/// Whether `name` is one of the systems only a distributed run's step pipeline has (those of
/// register_distributed_systems): a checkpoint leaves them out of its list of step systems, so that one written
/// on N ranks restarts on M.
bool distributed_only_system(std::string_view name);

/// Registers the built-in systems (solver and bookkeeping, and the distributed ones) in `r`.
void register_solver_systems(engine::system_registry& r);

/// The solver settings a case asks for (ε and the bed length are set at initialisation).
solver_settings settings_from_case(const case_config& c);

/// Checks the case's plug-ins against the registry: every name in `plugins` is a registered plug-in and its
/// [plugin.<name>] table holds only keys it accepts, with values of their kind. Throws input_error naming the
/// case file and the key (an unknown name lists the available plug-ins).
void validate_plugins(const case_config& c, const engine::system_registry& registry);

/// Whether the fluid set keeps the correction matrix L as a column: only where an output writes it
/// (`output.columns` empty, i.e. every column, or naming it). The gradients system applies each L_i as it
/// computes it and no system reads it back, so otherwise it is not stored (32 B per particle).
bool stores_correction_matrix(const output_config& out);

/// Registers the fluid columns the solver's systems use beyond those the generator fills (mass, density,
/// depth, gradients, accelerations, bed values, ...), and the correction matrix where `correction_matrix`.
void add_solver_fluid_columns(engine::particle_store& fluid, bool correction_matrix, bool surface_gradient = false);

/// A running simulation of one case.
class simulation {
 public:
  /// Sets up the world for `c` (no stepping yet); systems come from `registry`. Throws input_error for plug-ins
  /// the registry does not know or keys they do not accept (validate_plugins).
  simulation(case_config c, engine::backend_kind backend, int threads, const engine::system_registry& registry);
  /// Edits the step pipeline's recipe before initialise() or restore() builds it: drop, insert or
  /// re-parameterise systems (custom apps). A restore must use the same editor as the run that saved it.
  void set_step_recipe_editor(std::function<void(engine::pipeline_recipe&)> f) { edit_recipe_ = std::move(f); }
  /// The recipe the step pipeline was built from (after initialise or restore).
  const engine::pipeline_recipe& step_recipe() const { return step_recipe_; }
  /// Runs the case over the ranks of `comm` (before initialise; more than one rank: a distributed run). The
  /// communicator must outlive the simulation.
  void set_communicator(engine::communicator& comm) { comm_ = &comm; }
  /// Whether the run is spread over several ranks: each rank's fluid set holds the particles it owns (plus,
  /// between the halo build and the halo drop of a step, halo copies of its neighbours'); the wall, bed and
  /// buffer sets are replicated (every rank makes the same buffer changes: open_boundary_exchange.hpp).
  bool distributed() const { return comm_->size() > 1; }
  /// The ranks of the run.
  engine::communicator& comm() { return *comm_; }
  /// Throws input_error naming the first feature of the case that a distributed run does not support yet
  /// (plug-ins not marked for MPI); nothing on one rank.
  void check_distributable() const;
  /// Generates particles and runs the initialisation pass. Throws input_error for an impossible case. A
  /// distributed run builds the whole (deterministic) set-up on every rank and keeps each rank's part.
  void initialise();
  /// Collective (every rank, at the same point): from here to gather_end(), rank 0's fluid set is every
  /// rank's owned particles in id order and counter_total() and lost() are sums over the ranks, so that the
  /// outputs written on rank 0 are those of the whole run. No-op on one rank.
  void gather_begin();
  /// Ends gather_begin(): rank 0's own particles are back.
  void gather_end();
  /// Total fluid mass over every rank, summed in id order (collective in a distributed run; the same bits as
  /// total_mass() on one rank).
  double global_mass();
  /// Fluid particles over every rank (collective in a distributed run).
  std::size_t global_fluid_count();
  /// Collective in a distributed run: the total time of every system of the step (among them those that move
  /// rows between the ranks: load balance, migration, halo build, refreshes, copies and drops, the global time
  /// step) and of the whole steps, and the bytes received by the load balance, the migration and the halo, per
  /// rank and the largest over the ranks, as a table (rank 0; "" on the other ranks and on one rank).
  std::string distributed_timing_table();
  /// The distributed run's state (partition, halo, load-balance log); nullptr on one rank.
  const engine::distributed_run* distributed_state();
  /// Runs steps until the clock reaches `t` (steps land on it exactly), or until `*interrupt` becomes true
  /// between two steps (see set_interrupt).
  void advance_to(double t);
  /// Flag polled between steps (e.g. set by SIGINT) and between the stages of initialise() and restore(),
  /// which throw engine::interrupted_error when it is set; nullptr = none.
  void set_interrupt(const volatile std::sig_atomic_t* flag) { interrupt_ = flag; }
  /// Called after every step of advance_to (progress display); empty = none.
  void set_step_callback(std::function<void()> f) { on_step_ = std::move(f); }
  /// Whether the last advance_to stopped on the interrupt flag.
  bool interrupted() const { return interrupted_; }

  /// Writes a checkpoint (case text, overrides, clock, settings, system states, every particle set, the
  /// neighbour lists the next step reads) to `path` atomically (tmp + rename), so a killed run never leaves a
  /// corrupt checkpoint. `extra` is kept for the caller (e.g. the initial mass of the mass balance).
  /// Collective in a distributed run: the fluid particles and their lists are gathered to rank 0 in id order,
  /// the run's counts summed over the ranks, and rank 0 writes the one file a run on one rank would write
  /// (systems/solver/checkpoint.cpp); every rank throws input_error naming the file if rank 0 cannot write it.
  void save_checkpoint(const std::string& path, double extra);
  /// Instead of initialise(): rebuilds the sets and pipelines and restores the state of `path` (written by
  /// save_checkpoint for the same case, on any number of ranks); returns the caller's `extra`. Throws
  /// input_error on a bad file. In a distributed run every rank reads the whole file, keeps its part of the
  /// fluid (the partition of a fresh set-up) and rebuilds the halo the stored lists reach (collective; a file
  /// one rank cannot read is an input_error on every rank, before the first exchange).
  double restore(const std::string& path);
  /// The case text and overrides stored in a checkpoint, to build the case_config before restore().
  static case_config checkpoint_case(const std::string& path);
  /// Runs one step, landing no later than `stop`.
  void step(double stop);

  /// The world.
  engine::world& world() { return world_; }
  /// The case.
  const case_config& config() const { return case_; }
  /// Resolved settings.
  const solver_settings& settings() { return world_.get<solver_settings>(settings_resource); }
  /// The step pipeline.
  engine::pipeline& step_pipeline() { return step_; }
  /// The profiler (observing the step pipeline only).
  engine::profiler& profiler() { return profiler_; }
  /// The scheduler.
  engine::scheduler& scheduler() { return *scheduler_; }
  /// Total fluid mass of this rank's owned particles, summed in id order (deterministic, and the same bits
  /// whatever the store's order).
  double total_mass();
  /// Bytes held by every particle store, neighbour list and the systems' shared work arrays (engine/scratch.hpp;
  /// capacity), for memory reports.
  std::size_t memory_bytes();
  /// Fluid particles this rank owns now (every rank's while gathered, on rank 0).
  std::size_t fluid_count() { return world_.set("fluid").owned(); }
  /// Whether the case has walls / bed particles.
  bool has_walls() const { return !case_.walls.empty(); }
  /// Whether the case has bed particles (a flat bed needs none: b and n are set directly, which is what the
  /// Shepard interpolation of a constant gives exactly, with zero gradient and curvature).
  bool has_bed() const { return case_.bed.has_value() && (case_.bed->profile != "flat" || case_.bed->particles); }
  /// Whether the case has open boundaries (a buffer set).
  bool has_open_boundaries() const { return !case_.open_boundaries.empty(); }
  /// Mass that entered / left through open boundaries so far (0, 0 without them).
  std::pair<double, double> open_boundary_mass() const;
  /// Fluid lost so far other than through an open boundary (fluid/lost; zero if no system can lose any),
  /// carried across checkpoints.
  lost_fluid lost() const;
  /// A counter's total over the whole run (the profiler's since this process started, plus what a
  /// checkpoint carried from before a restart): splits, merges, wall_crossings, wall_reflections, ...
  double counter_total(const std::string& name) const;
  /// Fluid particles after the initialisation of the run (carried across restarts).
  std::size_t initial_particles() const { return initial_particles_; }
  /// Total fluid mass after the initialisation of the run (carried across restarts).
  double initial_mass() const { return initial_mass_; }
  /// Per [[fluid]] region: particles kept after clipping and the dry ones removed at initialisation (d <= 0).
  const std::vector<std::pair<std::size_t, std::size_t>>& region_counts() const { return region_counts_; }
  /// Whether there is bed data at all (slope and friction terms are needed).
  bool has_bed_data() const { return case_.bed.has_value(); }

 private:
  engine::pipeline_recipe make_recipe(bool initialisation);
  engine::pipeline make_pipeline(bool initialisation);
  void create_sets(std::vector<initial_water>* init);
  void fit_initial_depth(const std::vector<initial_water>& init);
  void finish_setup();
  void check_interrupt(const char* stage) const;
  void partition_fluid();
  /// A neighbour list as a checkpoint stores it: for each source row of the saved fluid set, in its order,
  /// the stable ids of the neighbours (offset as in engine::neighbour_list), so that it holds on any ranks.
  struct id_list {
    std::string name;                        ///< the list's resource (components/neighbours.hpp)
    std::vector<std::uint32_t> offset;       ///< size = sources + 1 (empty: never built)
    std::vector<engine::particle_id_t> id;   ///< neighbour ids
  };
  /// The stored lists of this rank's owned rows in id form; in a distributed run gathered to rank 0 in the id
  /// order of the sources (the order of the gathered fluid set), empty elsewhere. Collective.
  std::vector<id_list> lists_by_id();
  /// Rank 0 (or the one rank) writes the checkpoint file, between gather_begin and gather_end.
  void write_checkpoint(const std::string& path, double extra, const std::vector<id_list>& lists);
  /// After restore read `lists` (sources: the file's fluid rows, whose ids are `file_ids`): in a distributed
  /// run copies every owned row another rank's lists reach there as a halo row (the halo of the step that
  /// wrote the checkpoint, as far as the next step's forces read it), then sets every list on the owned rows.
  void restore_lists(const std::vector<id_list>& lists, const std::vector<engine::particle_id_t>& file_ids);
  /// (lattice area, largest initial area) pairs combined over the ranks by key, by lattice area (`local` itself on
  /// one rank). Collective.
  std::vector<std::pair<double, double>> global_block_maxima(std::vector<std::pair<double, double>> local);

  case_config case_;
  const engine::system_registry& registry_;
  engine::world world_;
  engine::pipeline init_;
  engine::pipeline step_;
  std::unique_ptr<engine::scheduler> scheduler_;
  std::unique_ptr<engine::scheduler> init_scheduler_;
  engine::profiler profiler_;
  const volatile std::sig_atomic_t* interrupt_ = nullptr;
  bool interrupted_ = false;
  std::function<void()> on_step_;
  std::function<void(engine::pipeline_recipe&)> edit_recipe_;
  engine::pipeline_recipe step_recipe_;
  std::size_t initial_particles_ = 0;
  std::vector<std::pair<std::size_t, std::size_t>> region_counts_;  // (generated after clipping, dry) per region
  double initial_mass_ = 0;
  std::map<std::string, double> carried_counters_;  // counter totals before a restart
  engine::communicator* comm_ = &engine::serial_comm();
  bool gathered_ = false;                            // between gather_begin and gather_end
  std::unique_ptr<engine::particle_store> own_fluid_;  // rank 0's own fluid set while gathered
  std::map<std::string, double> gathered_counters_;  // counter totals over the ranks while gathered
  lost_fluid gathered_lost_;                         // lost fluid over the ranks while gathered
  std::vector<double> mass_by_id_;                   // scratch of total_mass
};

}  // namespace swsph::systems
