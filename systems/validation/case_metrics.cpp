/// \file case_metrics.cpp
/// The metrics' observation loop, the particle counts, the probes and metrics.json (the gauges are in
/// case_metrics_gauges.cpp, the analytical references in case_metrics_references.cpp).

#include "systems/validation/case_metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/analytic/dam_break_solutions.hpp"
#include "systems/output/output_frames.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/kernels/kernels.hpp"

namespace swsph::systems {

using namespace components;

std::string metrics_time_tag(double t) {
  char buf[32];
  if (std::abs(t - std::round(t)) < 1e-9)
    std::snprintf(buf, sizeof buf, "%.0f", t);
  else
    std::snprintf(buf, sizeof buf, "%g", t);
  std::string s = buf;
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}

case_metrics::case_metrics(const case_config& c, std::string out_dir) : case_(c), out_dir_(std::move(out_dir)) {}

std::string case_metrics::csv_path(const std::string& name) const { return out_dir_ + "/" + name; }

void case_metrics::observe(simulation& sim, double t, bool final) {
  const double m = sim.total_mass();
  if (!started_) {  // the first observation: t = 0, or the restart time of a restarted run
    started_ = true;
    mass0_ = sim.initial_mass() > 0 ? sim.initial_mass() : m;  // the run's, also after a restart
    values_["particles_initial"] = static_cast<double>(sim.initial_particles());
    auto& w = sim.world();
    values_["virtual_particles"] = w.has_set("virtual") ? static_cast<double>(w.set("virtual").size()) : 0.0;
    values_["bed_particles"] = w.has_set("bed") ? static_cast<double>(w.set("bed").size()) : 0.0;
    // Gauge columns name fluid columns, some created by plug-ins: known only once the systems are attached.
    auto& f = w.set("fluid");
    for (const auto& col : case_.output.gauge_columns) {
      bool scalar = f.has(col);
      try {
        if (scalar) (void)f.column_data<real>(col);
      } catch (const engine::lookup_error&) {
        scalar = false;  // a matrix column
      }
      if (!scalar) {
        std::string known;
        for (const auto& n : f.column_names()) known += (known.empty() ? "" : ", ") + n;
        throw engine::input_error(case_.path + ": key 'output.gauge_columns': no scalar fluid column '" + col +
                                  "' (columns: " + known + ")");
      }
    }
  }
  // Balance error: mass now against initial + inflow − outflow (0, 0 without open boundaries).
  const auto [m_in, m_out] = sim.open_boundary_mass();
  if (!started_balance_) {  // the open-boundary tallies count from the run's start (restored on a restart)
    started_balance_ = true;
    in0_ = sim.initial_mass() > 0 ? 0.0 : m_in;
    out0_ = sim.initial_mass() > 0 ? 0.0 : m_out;
  }
  const double drift = mass0_ > 0 ? std::abs(m - (mass0_ + (m_in - in0_) - (m_out - out0_))) / mass0_ : 0.0;
  values_["mass_relative_drift"] = std::max(values_["mass_relative_drift"], drift);
  if (sim.has_open_boundaries()) {
    values_["inflow_mass"] = m_in - in0_;
    values_["outflow_mass"] = m_out - out0_;
  }
  const auto& type = case_.reference.type;
  const bool steady = type == "uniform_flow" || type == "steady_flow";
  if (type == "thacker" || steady || !case_.gauges.empty() || !case_.probes.empty()) {
    // One binning of the fluid per observation serves every point sampled below.
    auto& f = sim.world().set("fluid");
    const auto& st = sim.settings();
    sampler_.build(sim.scheduler().par(), f.get<position_x>(), f.get<position_y>(), f.get<smoothing_length>(),
                   f.get<mass>(), f.get<density>(), f.get<depth>(), f.get<velocity_x>(), f.get<velocity_y>(),
                   st.kernel, st.support, st.dim);
  }
  if ((type == "ritter" || type == "stoker") && t > 0) dam_break(sim, t, final ? "" : "_t" + metrics_time_tag(t));
  if (type == "lake_at_rest" && t > 0) lake_at_rest(sim, t, final);
  if (type == "thacker") thacker(sim, t, final);
  if (steady) steady_flow(sim, t, final);
  if (!case_.gauges.empty()) gauges(sim, t, final);
  if (type == "weir_drain" && final) weir_drain_reference(sim);
  if (!case_.probes.empty() && !out_dir_.empty()) probes(sim, t);
  record_counts(sim);
  if (case_.splitting.enabled || case_.merging.enabled) {
    counts_.emplace_back(t, sim.fluid_count());
    if (final && !out_dir_.empty()) {
      std::ofstream csv(csv_path("particle_count.csv"));
      csv << "time,particles\n";
      for (const auto& [tt, n] : counts_) csv << tt << "," << n << "\n";
    }
  }
}

void case_metrics::record_counts(simulation& sim) {
  values_["particles_final"] = static_cast<double>(sim.fluid_count());
  if (!case_.walls.empty()) {
    values_["wall_crossings"] = sim.counter_total("wall_crossings");
    values_["wall_reflections"] = sim.counter_total("wall_reflections");
  }
  if (case_.splitting.enabled) values_["splits_total"] = sim.counter_total("splits");
  if (case_.merging.enabled) values_["merges_total"] = sim.counter_total("merges");
  const auto gone = sim.lost();
  values_["lost_particles"] = static_cast<double>(gone.particles);
  values_["lost_mass"] = gone.mass;
}

void case_metrics::probes(simulation& sim, double t) {
  for (const auto& p : case_.probes) {
    const std::string path = csv_path("probe_" + p.name + ".csv");
    const std::string header = "time,s,x,y,depth,surface,u,v";
    // A restart into the same directory keeps the rows before its time (the first observation's).
    const bool fresh = !probes_started_ && !(t > 0 && keep_series_before(path, header, t));
    std::ofstream csv(path, fresh ? std::ios::trunc : std::ios::app);
    if (!csv) throw engine::input_error("cannot write '" + path + "'");
    if (fresh) csv << header << "\n";
    const double len = std::hypot(p.x1 - p.x0, p.y1 - p.y0);
    const std::size_t pk = static_cast<std::size_t>(&p - case_.probes.data());
    if (probe_bed_.size() <= pk) probe_bed_.resize(case_.probes.size());
    for (int k = 0; k < p.points; ++k) {
      const double f = static_cast<double>(k) / (p.points - 1);
      const double x = p.x0 + f * (p.x1 - p.x0), y = p.y0 + f * (p.y1 - p.y0);
      double d = 0, u = 0, v = 0;
      const bool wet = interpolate_at(sampler_, x, y, d, u, v);
      if (probe_bed_[pk].size() < static_cast<std::size_t>(p.points)) probe_bed_[pk].push_back(bed_at(sim, x, y));
      const double b = probe_bed_[pk][static_cast<std::size_t>(k)];
      csv << t << "," << f * len << "," << x << "," << y << "," << (wet ? d : 0.0) << "," << (wet ? b + d : b) << ","
          << (wet ? u : 0.0) << "," << (wet ? v : 0.0) << "\n";
    }
  }
  probes_started_ = true;
}

double case_metrics::bed_at(simulation& sim, double x, double y) const {
  auto& w = sim.world();
  if (!w.has_set("bed")) return case_.bed ? case_.bed->elevation : 0.0;  // flat (exact) or no bed
  // The Shepard sum of the bed interpolation (systems/bed_interpolation), over every bed particle.
  auto& bed = w.set("bed");
  auto bx = bed.get<position_x>(), by = bed.get<position_y>(), bb = bed.get<bed_elevation>();
  auto bh = bed.get<smoothing_length>(), bv = bed.get<area>();
  const auto& st = sim.settings();
  double S = 0, sb = 0;
  with_kernel(st.kernel, [&](auto kern) {
    for (std::size_t j = 0; j < bed.size(); ++j) {
      const double dx = x - bx[j], dy = y - by[j];
      const double r = std::sqrt(dx * dx + dy * dy);
      if (r <= 1e-9 || r >= st.support * bh[j]) continue;
      const double wv = kern.eval(static_cast<real>(r), bh[j], st.dim).w * bv[j];
      S += wv;
      sb += bb[j] * wv;
    }
  });
  return S > 0 ? sb / S : 0.0;
}

bool case_metrics::step_due(double t) const {
  if (case_.gauges.empty()) return false;
  return gauge_rows_.empty() || t - gauge_rows_.back()[0] >= case_.output.gauge_interval * (1 - 1e-9);
}

void case_metrics::after_step(simulation& sim) {
  if (!step_due(sim.world().clock().time)) return;
  const double t = sim.world().clock().time;
  auto& f = sim.world().set("fluid");
  const auto& st = sim.settings();
  sampler_.build(sim.scheduler().par(), f.get<position_x>(), f.get<position_y>(), f.get<smoothing_length>(),
                 f.get<mass>(), f.get<density>(), f.get<depth>(), f.get<velocity_x>(), f.get<velocity_y>(),
                 st.kernel, st.support, st.dim);
  sample_gauges(sim, t);
}

void case_metrics::write_json() const {
  if (out_dir_.empty()) return;
  std::ofstream f(out_dir_ + "/metrics.json");
  if (!f) throw engine::input_error("cannot write '" + out_dir_ + "/metrics.json'");
  f << "{\n";
  std::size_t k = 0;
  for (const auto& [name, v] : values_) {
    f << "  \"" << name << "\": ";
    if (std::isfinite(v)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.10g", v);
      f << buf;
    } else {
      f << "null";
    }
    f << (++k < values_.size() ? ",\n" : "\n");
  }
  f << "}\n";
  if (!f) throw engine::input_error("error while writing '" + out_dir_ + "/metrics.json'");
}

}  // namespace swsph::systems
