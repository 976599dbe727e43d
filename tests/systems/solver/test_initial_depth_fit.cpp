// Proves that water at rest starts flat on steep terrain: in a closed raster valley with 0.6 banks and a wavy floor, a
// reservoir given by its surface (12 m) has every particle's SPH surface b_i + d_i within 1 cm of 12 m after the
// mass fit (fit_depth, the default over a raster bed) with the seed's depth floor, and within 3.5 cm with the default
// min_depth (two shoreline particles at the fit's mass limit), while the unfitted start is off by decimetres.
// With splitting.reference = "lattice" the split trigger is ratio × Δ², not ratio × the fit's largest (outlier) area.
#include <doctest/doctest.h>
#include <gdal_priv.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "systems/solver/simulation.hpp"
#include "systems/splitting/particle_splitting.hpp"
#include "test_support.hpp"

using namespace swsph;
namespace fs = std::filesystem;

namespace {
/// A closed valley: banks of slope 0.6 either side of y = 30 m, ends rising as 0.004 (x − 60)², a 1 m wave along
/// the floor; a surface at 12 m wets |x − 60| < ~54 m and |y − 30| < ~20 m, with shorelines all round.
double valley(double x, double y) {
  return 0.004 * (x - 60) * (x - 60) + std::sin(x / 8.0) + 0.6 * std::abs(y - 30.0);
}

fs::path write_valley() {
  const auto dir = fs::temp_directory_path() / ("swsph_depth_fit_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  GDALAllRegister();
  auto* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  REQUIRE(drv);
  const int nx = 60, ny = 30;  // 2 m cells over [0, 120] × [0, 60]
  GDALDataset* ds = drv->Create((dir / "valley.tif").c_str(), nx, ny, 1, GDT_Float32, nullptr);
  REQUIRE(ds);
  double gt[6] = {0, 2, 0, 60, 0, -2};
  ds->SetGeoTransform(gt);
  std::vector<float> v(nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) v[j * nx + i] = static_cast<float>(valley(1 + 2 * i, 59 - 2 * j));
  CHECK(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float32, 0, 0) == CE_None);
  GDALClose(ds);
  return dir;
}

std::string case_text(const std::string& fit, const std::string& numerics) {
  return R"(
[numerics]
)" + numerics + R"(
[case]
name = "valley"
dimension = 2
[domain]
x = [0.0, 120.0]
y = [0.0, 60.0]
[time]
end = 1.0
[[fluid]]
x = [0.0, 120.0]
y = [0.0, 60.0]
spacing = 2.0
lattice = "square"
surface = 12.0
)" + fit + R"(
[bed]
profile = "raster"
file = "valley.tif"
manning = 0.03
)";
}

/// The largest |b_i + d_i − 12| after initialisation.
double surface_error(const fs::path& dir, const std::string& fit, const std::string& numerics = "") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  systems::simulation sim(systems::load_case_text(case_text(fit, numerics), (dir / "case.toml").string()),
                          engine::backend_kind::serial, 1, reg);
  sim.initialise();
  auto& f = sim.world().set("fluid");
  auto b = f.get<components::bed_elevation>();
  auto d = f.get<components::depth>();
  double e = 0;
  for (std::size_t i = 0; i < f.size(); ++i) e = std::max(e, std::abs(static_cast<double>(b[i] + d[i]) - 12.0));
  CHECK(f.size() > 200);
  return e;
}
}  // namespace

TEST_CASE("a reservoir over a steep raster valley starts flat within 1 cm (3.5 cm at two shoreline particles)") {
  // With the seed's depth floor (h <= 4 h0) every particle is within 1 cm. With the default min_depth the thin
  // shoreline particles' h follows the density law, and two of them reach the fit's mass limit (held, as at a free
  // face): 3.1 cm there, the other fitted particles within the fit's 2.1 mm.
  const auto dir = write_valley();
  const double fitted = surface_error(dir, "");
  const double fitted_floor = surface_error(dir, "", "h_cap_factor = 4.0");
  const double unfitted = surface_error(dir, "fit_depth = false");
  MESSAGE("largest surface error: fitted " << fitted << " m (" << fitted_floor << " m with h <= 4 h0), unfitted "
                                           << unfitted << " m");
  CHECK(fitted_floor < 0.01);
  CHECK(fitted < 0.035);
  CHECK(unfitted > 0.1);
  fs::remove_all(dir);
}

TEST_CASE("splitting.reference = \"lattice\": a fitted block's outlier areas do not set its split trigger") {
  // The fit gives the particles at the ends of the valley several Δ² of area (water put back where the kernel
  // reaches past the shore), so the seed's reference (the largest initial area) is a multiple of the lattice
  // cell; with reference = "lattice" the trigger is ratio × Δ² whatever the fit did.
  const auto dir = write_valley();
  auto reference = [&](const std::string& choice) {
    engine::system_registry reg;
    systems::register_solver_systems(reg);
    const std::string text = case_text("", "") + "[splitting]\narea_ratio = 3.0\n" + choice +
                             "\n[[splitting.zone]]\nx = [0.0, 120.0]\ny = [0.0, 60.0]\n";
    systems::simulation sim(systems::load_case_text(text, (dir / "case.toml").string()), engine::backend_kind::serial,
                            1, reg);
    sim.initialise();
    auto& f = sim.world().set("fluid");
    auto m = f.get<components::mass>();
    auto rho = f.get<components::density>();
    double amax = 0;
    for (std::size_t i = 0; i < f.size(); ++i) amax = std::max(amax, static_cast<double>(m[i] / rho[i]));
    auto& node = sim.step_pipeline().nodes()[sim.step_pipeline().index_of("particle_splitting")];
    const auto& ss = static_cast<systems::particle_splitting&>(*node.sys).settings();
    return std::pair{ss.reference_area(4.0), amax};  // the block's lattice cell: 2 m × 2 m
  };
  const auto [seed_ref, seed_max] = reference("");
  const auto [lattice_ref, lattice_max] = reference("reference = \"lattice\"");
  MESSAGE("reference area: largest_initial " << seed_ref << " m², lattice " << lattice_ref << " m²");
  CHECK(seed_ref == seed_max);
  CHECK(seed_ref > 1.5 * 4.0);
  CHECK(lattice_ref == 4.0);
  CHECK(lattice_max == seed_max);
  fs::remove_all(dir);
}
