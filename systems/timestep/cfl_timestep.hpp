#pragma once
/// \file cfl_timestep.hpp
/// System `cfl_timestep` — the time step of the seed's eq. 10 (scheme.md §13), a parallel min-reduction
/// over the state at t^n:
///   Δt = min(Δt_max, CFL·min_i min(h_i, c_h√V_b,min)/(|u_i| + c_i), CFL·τ_wall),
///   τ_wall = min over images k of particle i within κh_i of 0.5 r_ik/(|u_i·e_ik| + 10⁻¹⁰),
/// then shortened so the step lands exactly on the next stop (output time, end time) in clock.next_stop.
/// A fixed step (`fixed_step`) uses Δt_max, also shortened to land on stops.
///
/// Reads:  fluid/velocity_x, velocity_y, depth, smoothing_length, position_x, position_y,
///         reference_smoothing_length; virtual/* (with walls); neighbours/fluid_virtual; solver/settings.
/// Writes: clock (dt). Counters: timestep_flow_limited / timestep_bed_limited / timestep_wall_limited: steps
///         whose Δt was set by the flow term with h_i, by the flow term with the bed length c_h√V_b,min (1-D:
///         c_h V_b,min, the bed spacing), or by τ_wall; the other steps were set by Δt_max or a stop.
/// The bed length is why a 1-D run with a bed finer than its fluid steps ~10× below the flow's CFL step (issue 14),
/// and it is needed. Measured on tests/data/stress/reservoir_1d.toml to 10 s with bed.spacing = 0.005 (fluid
/// 0.05 m): 20 558 steps as written; without the bed term 1475 steps, but 10 % of the particles end more than 5 m
/// from the small-step run at 5 s (the front runs over the hump's bed particles without seeing them); with the
/// bed length over |u_i| alone (no wave speed) 15 457 steps and every particle within 0.045 m — no more than
/// the 0.068 m between the 0.05 m and 0.005 m beds, so not worth a departure from eq. 10. A bed as fine as the
/// fluid does not bind the step at the start; a 1-D user who wants larger steps gives the bed the fluid's spacing.
/// Cost: the flow term is taken a lane-width block of rows at a time; a row's images are built only where a lower
/// bound of its wall term (each image at least as far as its virtual particle, |u·e| ≤ |u|) does not clear its
/// block's least flow term, which leaves the step and the counters exactly as they were. On DBDB at 0.005 m, 2 340
/// of the 39 851 rows have images and 28 a step need them: 0.50 → 0.11 ms a step at 1 thread (TBB, 2 threads: 0.12).
/// Phase:  timestep.   Timing group: A(t).
/// Choices (scheme.md §13, §21.6-7): τ_wall is the time to cover half the distance to an image (the code's
/// 0.5 r/(|u·x| + 10⁻¹⁰) has units s/m); a step is never of zero length (the code takes a zero step before
/// every output); a non-finite Δt stops the run with the offending particle's id.

#include "engine/system.hpp"

namespace swsph::systems {

/// The CFL time-step system.
class cfl_timestep final : public engine::system {
 public:
  /// `walls`: whether a virtual set exists.
  explicit cfl_timestep(bool walls) : walls_(walls) {}
  std::string name() const override { return "cfl_timestep"; }
  engine::phase phase() const override { return engine::phase::timestep; }
  engine::timing_group group() const override { return engine::timing_group::acceleration; }
  void declare(engine::access& a) const override;
  void run(engine::step_context& ctx) override;

 private:
  bool walls_;
};

}  // namespace swsph::systems
