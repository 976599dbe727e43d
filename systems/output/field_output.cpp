/// \file field_output.cpp
/// VTU/PVD, particle CSV and raster output at the case's output times, numbered by frame.

#include "systems/output/field_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/output/particle_csv.hpp"

namespace swsph::systems {

using namespace components;

namespace {
/// The derived columns of `f` (field_output.hpp) into `surface` and `area`.
void derived_values(engine::particle_store& f, std::vector<real>& surface, std::vector<real>& area) {
  surface.resize(f.size());
  auto b = f.get<bed_elevation>();
  auto d = f.get<depth>();
  for (std::size_t i = 0; i < f.size(); ++i) surface[i] = b[i] + d[i];
  auto m = f.get<mass>();
  auto rho = f.get<density>();
  area.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) area[i] = rho[i] > 0 ? m[i] / rho[i] : real(0);
}
}  // namespace

const std::vector<std::string>& field_output::derived_column_names() {
  static const std::vector<std::string> names{"surface_elevation", "area"};
  return names;
}

field_output::field_output(const case_config& c, std::string out_dir, simulation& sim, bool particles_csv,
                           int ranks)
    : case_(c),
      ranks_(ranks),
      dir_(std::move(out_dir)),
      particles_csv_(particles_csv),
      frames_(c, dir_, sim.world().clock().time) {
  auto& f = sim.world().set("fluid");
  const auto& derived = derived_column_names();
  // Unknown output columns are a case-file error, reported before the run starts.
  for (const auto& col : case_.output.columns)
    if (!f.has(col) && std::find(derived.begin(), derived.end(), col) == derived.end()) {
      auto known = vtu_writable_columns(f);
      known.insert(known.end(), derived.begin(), derived.end());
      throw engine::input_error(case_.path + ": key 'output.columns': unknown fluid column '" + col +
                                "' (columns: " + join_names(known) + ")");
    }
  if (case_.output.vtu) {
    pvd_ = std::make_unique<pvd_collection>(dir_ + "/fluid.pvd");
    for (const auto& fr : frames_.frames())  // a restart into the same directory: the frames kept
      for (const auto& file : fr.files)  // (.vtu of one rank, .pvtu of several; not their pieces)
        if (file.rfind("fluid_", 0) == 0 && file.find('/') == std::string::npos &&
            (file.ends_with(".vtu") || file.ends_with(".pvtu")))
          pvd_->add(fr.time, file);
  }
  if (case_.output.raster_cell > 0 && case_.dimension == 2) {
    raster_ = std::make_unique<raster_accumulator>(
        raster_for_domain(case_.x_min, case_.x_max, case_.y_min, case_.y_max, case_.output.raster_cell),
        sim.settings().kernel, sim.settings().support);
    // A restart into the same directory: the maxima go on from those of the frames before.
    const auto& maxima = frames_.running_maxima();
    if (std::find(maxima.begin(), maxima.end(), "max_depth.asc") != maxima.end() &&
        std::find(maxima.begin(), maxima.end(), "max_speed.asc") != maxima.end())
      raster_->resume_maxima(dir_ + "/max_depth.asc", dir_ + "/max_speed.asc");
  }
  if (case_.output.flood_maps) maps_ = std::make_unique<flood_maps>(case_, sim, dir_);
  if (case_.output.walls && sim.world().has_set("virtual"))
    write_vtu(dir_ + "/virtual.vtu", sim.world().set("virtual"), {}, 0.0);
}

bool field_output::due(const case_config& c, double t, bool final) {
  if (c.output.vtu_times.empty()) return true;
  for (double v : c.output.vtu_times)
    if (std::abs(v - t) <= 1e-9 * std::max(1.0, std::abs(t))) return true;
  return final;
}

bool field_output::step_due(double t) const { return maps_ && maps_->due(t); }

void field_output::after_step(simulation& sim) {
  const double t = sim.world().clock().time;
  if (maps_ && maps_->due(t)) maps_->sample(sim, t);
}

void field_output::write(simulation& sim, double t, bool final) {
  auto& f = sim.world().set("fluid");
  if (maps_) {  // sampled at every output and rewritten, so a stopped run keeps its maps
    maps_->sample(sim, t);
    for (const auto& name : maps_->write()) frames_.add_running_maximum(name);
  }
  if (raster_) {  // the maxima over every output, kept current so that a restart can take them over
    raster_->sample(sim.scheduler().par(), f.get<position_x>(), f.get<position_y>(),
                    f.get<smoothing_length>(), f.get<mass>(), f.get<density>(), f.get<depth>(),
                    f.get<velocity_x>(), f.get<velocity_y>());
    for (const char* name : {"max_depth.asc", "max_speed.asc"}) frames_.add_running_maximum(name);
    raster_->write_asc(dir_ + "/max_depth.asc", raster_field::max_depth);
    raster_->write_asc(dir_ + "/max_speed.asc", raster_field::max_speed);
  }
  const bool fields = due(case_, t, final);
  if (!fields && !particles_csv_) {
    if (raster_ || maps_) frames_.write();
    return;
  }
  derived_values(f, surface_, area_);
  const std::vector<derived_column> derived{{"surface_elevation", surface_}, {"area", area_}};
  const std::size_t k = frames_.frame_at(t);
  auto file = [&](const char* stem, const char* ext) {
    const auto name = output_frames::file_name(stem, k, ext);
    frames_.add_file(t, name);
    return name;
  };
  if (fields && pvd_ && ranks_ > 1) {
    const auto name = file("fluid", "pvtu");
    std::vector<std::string> pieces;
    for (int r = 0; r < ranks_; ++r) pieces.push_back(piece_name(k, r));
    for (const auto& p : pieces) frames_.add_file(t, p);
    write_pvtu(dir_ + "/" + name, f, case_.output.columns, derived, pieces);
    pvd_->add(t, name);
  } else if (fields && pvd_) {
    const auto name = file("fluid", "vtu");
    write_vtu(dir_ + "/" + name, f, case_.output.columns, t, derived);
    pvd_->add(t, name);
  }
  if (particles_csv_)
    write_particles_csv(dir_ + "/" + file("particles", "csv"), f, case_.output.columns, derived);
  if (fields && raster_) {
    raster_->write_asc(dir_ + "/" + file("depth", "asc"), raster_field::depth);
    raster_->write_asc(dir_ + "/" + file("speed", "asc"), raster_field::speed);
  }
  frames_.write();
}

std::string field_output::piece_name(std::size_t k, int rank) {
  const auto vtu = output_frames::file_name("fluid", k, "vtu");  // fluid_NNNN.vtu
  const auto stem = vtu.substr(0, vtu.size() - 4);
  return stem + "/" + stem + "_" + std::to_string(rank) + ".vtu";
}

void field_output::write_piece(const case_config& c, const std::string& out_dir, simulation& sim, double t,
                               bool final, int rank) {
  if (!c.output.vtu || !due(c, t, final)) return;
  const output_frames frames(c, out_dir, 0.0);  // the numbering only (reads no file)
  const auto name = piece_name(frames.frame_at(t), rank);
  const auto folder = std::filesystem::path(out_dir + "/" + name).parent_path();
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);  // every rank: one of them makes it
  if (!std::filesystem::is_directory(folder))
    throw engine::input_error("cannot create output directory '" + folder.string() + "': " + ec.message());
  // This rank's owned particles (no halo rows) in id order.
  auto& f = sim.world().set("fluid");
  // (Each row placed at its id, then read in id order: ids are unique and below the store's next id.)
  constexpr std::uint32_t none = ~std::uint32_t(0);
  std::vector<std::uint32_t> at_id(f.next_id(), none), rows;
  const auto ids = f.ids();
  for (std::size_t i = 0; i < f.owned(); ++i) at_id[ids[i]] = static_cast<std::uint32_t>(i);
  rows.reserve(f.owned());
  for (const auto row : at_id)
    if (row != none) rows.push_back(row);
  auto piece = f.empty_copy();
  piece.unpack_rows(f.pack_rows(rows));
  std::vector<real> surface, area;
  derived_values(piece, surface, area);
  const std::vector<derived_column> derived{{"surface_elevation", surface}, {"area", area}};
  write_vtu(out_dir + "/" + name, piece, c.output.columns, t, derived);
}

}  // namespace swsph::systems
