/// \file field_output.cpp
/// VTU/PVD and raster output at the case's output times.

#include "systems/output/field_output.hpp"

#include <cmath>
#include <cstdio>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"

namespace swsph::systems {

using namespace components;

field_output::field_output(const case_config& c, std::string out_dir, simulation& sim)
    : case_(c), dir_(std::move(out_dir)) {
  // The free-surface elevation is derived (b + d); the simulation keeps a column for it that is filled here.
  auto& f = sim.world().set("fluid");
  // Unknown output columns are a case-file error, reported before the run starts.
  for (const auto& col : case_.output.columns)
    if (!f.has(col)) {
      std::string known;
      for (const auto& n : vtu_writable_columns(f)) known += (known.empty() ? "" : ", ") + n;
      throw engine::input_error(case_.path + ": key 'output.columns': unknown fluid column '" + col +
                                "' (columns: " + known + ")");
    }
  if (case_.output.vtu) pvd_ = std::make_unique<pvd_collection>(dir_ + "/fluid.pvd");
  if (case_.output.raster_cell > 0 && case_.dimension == 2)
    raster_ = std::make_unique<raster_accumulator>(
        raster_for_domain(case_.x_min, case_.x_max, case_.y_min, case_.y_max, case_.output.raster_cell),
        sim.settings().kernel, sim.settings().support);
  if (case_.output.walls && sim.world().has_set("virtual"))
    write_vtu(dir_ + "/virtual.vtu", sim.world().set("virtual"), {}, 0.0);
}

bool field_output::due(double t, bool final) const {
  if (case_.output.vtu_times.empty()) return true;
  for (double v : case_.output.vtu_times)
    if (std::abs(v - t) <= 1e-9 * std::max(1.0, std::abs(t))) return true;
  return final;
}

void field_output::write(simulation& sim, double t, bool final) {
  auto& f = sim.world().set("fluid");
  if (raster_)
    raster_->sample(sim.scheduler().par(), f.get<position_x>(), f.get<position_y>(), f.get<smoothing_length>(),
                    f.get<mass>(), f.get<density>(), f.get<depth>(), f.get<velocity_x>(), f.get<velocity_y>());
  if (!due(t, final)) return;
  ++count_;
  {
    auto eta = f.column_data<real>("surface_elevation");
    auto b = f.get<bed_elevation>();
    auto d = f.get<depth>();
    for (std::size_t i = 0; i < f.size(); ++i) eta[i] = b[i] + d[i];
  }
  char name[64];
  if (pvd_) {
    std::snprintf(name, sizeof name, "fluid_%04zu.vtu", count_);
    write_vtu(dir_ + "/" + name, f, case_.output.columns, t);
    pvd_->add(t, name);
  }
  if (raster_) {
    std::snprintf(name, sizeof name, "_%04zu.asc", count_);
    raster_->write_asc(dir_ + "/depth" + name, raster_field::depth);
    raster_->write_asc(dir_ + "/speed" + name, raster_field::speed);
    raster_->write_asc(dir_ + "/max_depth.asc", raster_field::max_depth);
    raster_->write_asc(dir_ + "/max_speed.asc", raster_field::max_speed);
  }
}

}  // namespace swsph::systems
