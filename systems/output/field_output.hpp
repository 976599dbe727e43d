#pragma once
/// \file field_output.hpp
/// The run's field output, driven by the case's [output] table: fluid_NNNN.vtu files listed in fluid.pvd
/// (ParaView), virtual.vtu once (optional), and in 2-D ESRI ASCII rasters (depth_NNNN.asc, speed_NNNN.asc at
/// each VTU time, max_depth.asc / max_speed.asc over every output so far, rewritten at each VTU time).
/// Every file is written atomically (tmp + rename), so a killed run leaves only complete files.

#include <memory>
#include <string>

#include "systems/output/raster_output.hpp"
#include "systems/output/vtu_writer.hpp"
#include "systems/setup/case_file.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::systems {

/// Writes the fields of one run.
class field_output {
 public:
  /// For case `c` into `out_dir`.
  field_output(const case_config& c, std::string out_dir, simulation& sim);
  /// Called at t = 0 and at every output stop (`final` at the last).
  void write(simulation& sim, double t, bool final);

 private:
  bool due(double t, bool final) const;
  case_config case_;
  std::string dir_;
  std::unique_ptr<pvd_collection> pvd_;
  std::unique_ptr<raster_accumulator> raster_;
  std::size_t count_ = 0;
};

}  // namespace swsph::systems
