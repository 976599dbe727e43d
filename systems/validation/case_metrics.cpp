/// \file case_metrics.cpp
/// Reference comparisons of the validation cases.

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

namespace {
std::string time_tag(double t) {
  char buf[32];
  if (std::abs(t - std::round(t)) < 1e-9)
    std::snprintf(buf, sizeof buf, "%.0f", t);
  else
    std::snprintf(buf, sizeof buf, "%g", t);
  std::string s = buf;
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}

/// The comma-separated numbers of one CSV line (a cell that is not a number reads as 0).
std::vector<double> csv_numbers(const std::string& line) {
  std::vector<double> r;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
  return r;
}
}  // namespace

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
  if ((type == "ritter" || type == "stoker") && t > 0) dam_break(sim, t, final ? "" : "_t" + time_tag(t));
  if (type == "lake_at_rest" && t > 0) lake_at_rest(sim, t, final);
  if (type == "thacker") thacker(sim, t, final);
  if (steady) steady_flow(sim, t, final);
  if (!case_.gauges.empty()) gauges(sim, t, final);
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

void case_metrics::after_step(simulation& sim) {
  if (case_.gauges.empty()) return;
  const double t = sim.world().clock().time;
  if (!gauge_rows_.empty() && t - gauge_rows_.back()[0] < case_.output.gauge_interval * (1 - 1e-9)) return;
  auto& f = sim.world().set("fluid");
  const auto& st = sim.settings();
  sampler_.build(sim.scheduler().par(), f.get<position_x>(), f.get<position_y>(), f.get<smoothing_length>(),
                 f.get<mass>(), f.get<density>(), f.get<depth>(), f.get<velocity_x>(), f.get<velocity_y>(),
                 st.kernel, st.support, st.dim);
  sample_gauges(sim, t);
}

void case_metrics::sample_gauges(simulation& sim, double t) {
  if (!gauge_rows_.empty() && !(gauge_rows_.back()[0] < t)) return;  // sampled at this time already
  if (gauge_bed_.empty())
    for (const auto& g : case_.gauges) gauge_bed_.push_back(bed_at(sim, g.x, g.y));
  std::vector<double> row{t};
  auto& f = sim.world().set("fluid");
  for (std::size_t k = 0; k < case_.gauges.size(); ++k) {
    const auto& g = case_.gauges[k];
    double d = 0, u = 0, v = 0;
    const bool wet = interpolate_at(sampler_, g.x, g.y, d, u, v);
    const double b = gauge_bed_[k];
    row.insert(row.end(), {wet ? d : 0.0, wet ? b + d : b, wet ? u : 0.0, wet ? v : 0.0});
    if (case_.output.gauge_columns.empty()) continue;
    const double weight = wet ? sampler_.at(g.x, g.y).weight : 0.0;
    for (const auto& col : case_.output.gauge_columns)
      row.push_back(wet ? sampler_.weighted(g.x, g.y, f.column_data<real>(col)) / weight : 0.0);
  }
  if (!out_dir_.empty()) write_gauge_row(row);
  gauge_rows_.push_back(std::move(row));
}

void case_metrics::gauges(simulation& sim, double t, bool final) {
  sample_gauges(sim, t);
  if (final && case_.reference.type == "gauges") compare_gauges();
  if (final && case_.reference.type == "gauge_peaks") compare_gauge_peaks();
}

void case_metrics::compare_gauge_peaks() {
  const auto file = read_gauge_peaks(case_.reference.file);
  if (!file.error.empty()) throw engine::input_error(case_.path + ": key 'reference.file': " + file.error);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double sum_abs = 0, sum_rel = 0;
  for (const auto& p : file.rows) {
    const auto it = std::find_if(case_.gauges.begin(), case_.gauges.end(), [&](const auto& g) { return g.name == p.name; });
    const std::size_t g = static_cast<std::size_t>(it - case_.gauges.begin());
    const std::size_t col = 1 + gauge_stride() * g;  // depth; surface is col + 1
    // Arrival as for measured series: the depth rises arrival_depth above its first value (or exceeds it).
    const double dz = case_.reference.arrival_depth;
    const double d0 = gauge_rows_.front()[col];
    const double on = d0 > dz ? d0 + dz : dz;
    double peak = -std::numeric_limits<double>::infinity(), arrival = nan;
    for (const auto& r : gauge_rows_) {
      peak = std::max(peak, r[col + 1]);
      if (std::isnan(arrival) && r[col] > on) arrival = r[0];
    }
    const double err = peak - p.max_surface;
    const double rel = p.arrival > 0 ? std::abs(arrival - p.arrival) / p.arrival : nan;
    values_[p.name + "_max_surface_m"] = peak;
    values_[p.name + "_max_surface_error_m"] = err;
    values_[p.name + "_arrival_s"] = arrival;
    values_[p.name + "_arrival_error_s"] = arrival - p.arrival;
    values_[p.name + "_arrival_relative_error"] = rel;
    sum_abs += std::abs(err);
    sum_rel += rel;
  }
  const double n = static_cast<double>(file.rows.size());
  values_["model_gauges_max_surface_mae_m"] = sum_abs / n;
  values_["model_gauges_arrival_mean_relative_error"] = sum_rel / n;
}

// gauges.csv grows by one flushed row per output, so a run that stops early (killed, or an error mid-run)
// keeps its series. The first row of a run that starts after t = 0 (a restart) into a directory whose
// gauges.csv has the same header first takes over that file's rows before its own time, so the series and
// the gauge metrics continue across the restart.
void case_metrics::write_gauge_row(const std::vector<double>& row) {
  const std::string path = csv_path("gauges.csv");
  std::string header;  // needed only for the first row of a run
  if (!gauges_started_) {
    header = "time";
    for (const auto& g : case_.gauges) {
      header += "," + g.name + "_depth," + g.name + "_surface," + g.name + "_u," + g.name + "_v";
      for (const auto& col : case_.output.gauge_columns) header += "," + g.name + "_" + col;
    }
  }
  if (!gauges_started_ && row[0] > 0) {
    std::ifstream old(path);
    std::string line;
    if (old && std::getline(old, line) && line == header) {
      std::vector<std::vector<double>> earlier;
      while (std::getline(old, line)) {
        std::vector<double> r = csv_numbers(line);
        if (r.size() != row.size() || !(r[0] < row[0])) break;
        earlier.push_back(std::move(r));
      }
      gauge_rows_ = std::move(earlier);
    }
  }
  std::ofstream csv(path, gauges_started_ ? std::ios::app : std::ios::trunc);
  if (!csv) throw engine::input_error("cannot write '" + path + "'");
  auto put = [&](const std::vector<double>& r) {
    for (std::size_t k = 0; k < r.size(); ++k) csv << r[k] << (k + 1 < r.size() ? "," : "\n");
  };
  if (!gauges_started_) {
    csv << header << "\n";
    for (const auto& r : gauge_rows_) put(r);
  }
  put(row);
  csv.flush();
  gauges_started_ = true;
}

void case_metrics::compare_gauges() {
  const auto& path = case_.reference.file;
  std::ifstream f(path);
  if (!f) throw engine::input_error("cannot read measured gauges '" + path + "'");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  if (cols.empty() || cols[0] != "time_s") throw engine::input_error(path + ": first column must be time_s");
  std::vector<std::vector<double>> data;  // rows
  std::size_t lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<double> r = csv_numbers(line);
    if (r.size() != cols.size()) throw engine::input_error(path + ":" + std::to_string(lineno) + ": wrong column count");
    data.push_back(std::move(r));
  }
  const double t_end = gauge_rows_.back()[0];
  for (std::size_t g = 0; g < case_.gauges.size(); ++g) {
    const auto& name = case_.gauges[g].name;
    const auto& want = case_.gauges[g].measured;
    const auto it = std::find(cols.begin(), cols.end(), want);
    if (it == cols.end()) throw engine::input_error(path + ": no column '" + want + "' for gauge '" + name + "'");
    const std::size_t col = static_cast<std::size_t>(it - cols.begin());
    // Computed depth at time t by linear interpolation of the outputs.
    auto computed = [&](double t) {
      const auto& R = gauge_rows_;
      auto hi = std::lower_bound(R.begin(), R.end(), t, [](const auto& r, double v) { return r[0] < v; });
      if (hi == R.begin()) return (*hi)[1 + gauge_stride() * g];
      if (hi == R.end()) return R.back()[1 + gauge_stride() * g];
      auto lo = hi - 1;
      const double w = ((*hi)[0] - (*lo)[0]) > 0 ? (t - (*lo)[0]) / ((*hi)[0] - (*lo)[0]) : 0.0;
      return (1 - w) * (*lo)[1 + gauge_stride() * g] + w * (*hi)[1 + gauge_stride() * g];
    };
    double sum = 0, peak_e = 0, peak_c = 0;
    std::size_t n = 0;
    double arrive_e = -1, arrive_c = -1;
    // Arrival: the first time the depth rises arrival_depth above its initial value (a gauge that starts dry
    // or below arrival_depth: the first time it exceeds arrival_depth), measured and computed alike.
    const double dz = case_.reference.arrival_depth;
    auto threshold = [dz](double initial) { return initial > dz ? initial + dz : dz; };
    const double e_on = data.empty() ? dz : threshold(data.front()[col]);
    const double c_on = threshold(gauge_rows_.front()[1 + gauge_stride() * g]);
    for (const auto& r : data) {
      if (r[0] > t_end) break;
      const double e = r[col], c = computed(r[0]);
      sum += std::abs(c - e);
      peak_e = std::max(peak_e, e);
      ++n;
      if (arrive_e < 0 && e > e_on) arrive_e = r[0];
    }
    for (const auto& r : gauge_rows_) {
      peak_c = std::max(peak_c, r[1 + gauge_stride() * g]);
      if (arrive_c < 0 && r[1 + gauge_stride() * g] > c_on) arrive_c = r[0];
    }
    values_[name + "_nmae"] = n && peak_e > 0 ? sum / static_cast<double>(n) / peak_e : 0.0;
    values_[name + "_peak_error"] = peak_e > 0 ? (peak_c - peak_e) / peak_e : 0.0;
    values_[name + "_arrival_error_s"] =
        (arrive_c >= 0 && arrive_e >= 0) ? arrive_c - arrive_e : std::numeric_limits<double>::quiet_NaN();
  }
}

void case_metrics::dam_break(simulation& sim, double t, const std::string& suffix) {
  auto& f = sim.world().set("fluid");
  auto x = f.get<position_x>();
  auto d = f.get<depth>();
  auto u = f.get<velocity_x>();
  const auto& r = case_.reference;
  const double g = case_.gravity;
  const analytic::stoker_solution stoker(r.depth_left, r.depth_right, r.dam, g);
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return x[a] < x[b]; });
  std::vector<double> cd, ed, cs, es;
  std::ofstream csv;
  if (!out_dir_.empty()) {
    csv.open(csv_path("profile" + (suffix.empty() ? "_t" + time_tag(t) : suffix) + ".csv"));
    csv << "x,depth,speed,exact_depth,exact_speed,in_window\n";
  }
  for (auto i : order) {
    const auto ex = r.type == "ritter" ? analytic::ritter(x[i], t, r.dam, r.depth_left, g) : stoker.at(x[i], t);
    const bool in = ex.depth >= r.min_depth && ex.depth > 0;
    if (in) {
      cd.push_back(d[i]);
      ed.push_back(ex.depth);
      cs.push_back(std::abs(u[i]));
      es.push_back(std::abs(ex.velocity));
    }
    if (csv.is_open())
      csv << x[i] << "," << d[i] << "," << std::abs(u[i]) << "," << ex.depth << "," << std::abs(ex.velocity) << ","
          << (in ? 1 : 0) << "\n";
  }
  // Pointwise relative errors only where the exact value is at least 5 % of its scale (h_left, √(g h_left)):
  // |c − e|/|e| is meaningless where e → 0 (rarefaction head for the speed, the front for the depth).
  const auto sd = analytic::compare(cd, ed, 0.05 * r.depth_left);
  const auto ss = analytic::compare(cs, es, 0.05 * std::sqrt(g * r.depth_left));
  auto l1 = [](const std::vector<double>& c, const std::vector<double>& e) {
    double num = 0, den = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      num += std::abs(c[k] - e[k]);
      den += std::abs(e[k]);
    }
    return den > 0 ? num / den : 0.0;
  };
  values_["depth_relative_l1_error" + suffix] = l1(cd, ed);
  values_["speed_relative_l1_error" + suffix] = l1(cs, es);
  values_["depth_mean_absolute_error" + suffix] = sd.mean_abs;
  values_["depth_mean_relative_error" + suffix] = sd.mean_rel;
  values_["depth_error_std_dev" + suffix] = sd.std_dev;
  values_["speed_mean_absolute_error" + suffix] = ss.mean_abs;
  values_["speed_mean_relative_error" + suffix] = ss.mean_rel;
  values_["speed_error_std_dev" + suffix] = ss.std_dev;
  values_["samples" + suffix] = static_cast<double>(sd.count);
  if (r.type == "stoker" && !order.empty()) {
    // Shock: scanning from the right, where the depth first exceeds the mean of h* and h_r.
    const double mid = 0.5 * (stoker.h_star + r.depth_right);
    double xs = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = order.size() - 1; k > 0; --k) {
      const auto a = order[k - 1], b = order[k];
      if (d[a] >= mid && d[b] < mid) {
        xs = x[a] + (mid - d[a]) * (x[b] - x[a]) / (d[b] - d[a]);
        break;
      }
    }
    const double dx_right = case_.fluid.back().spacing;
    values_["shock_position_error_dx" + suffix] = (xs - (r.dam + stoker.shock_speed * t)) / dx_right;
  }
}

void case_metrics::lake_at_rest(simulation& sim, double t, bool final) {
  auto& f = sim.world().set("fluid");
  auto d = f.get<depth>();
  auto b = f.get<bed_elevation>();
  auto u = f.get<velocity_x>();
  auto v = f.get<velocity_y>();
  double dev = 0, sp = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    dev = std::max(dev, std::abs(static_cast<double>(b[i] + d[i]) - case_.reference.surface));
    sp = std::max(sp, std::hypot(static_cast<double>(u[i]), static_cast<double>(v[i])));
  }
  series_.push_back({t, dev, sp});
  values_["max_surface_deviation"] = std::max(values_["max_surface_deviation"], dev);
  values_["max_speed"] = std::max(values_["max_speed"], sp);
  if (!final) return;
  values_["max_surface_deviation_final"] = dev;
  values_["max_speed_final"] = sp;
  const std::size_t half = series_.size() / 2;
  double first = 0, second = 0;
  for (std::size_t k = 0; k < series_.size(); ++k) {
    double& slot = k < half ? first : second;
    slot = std::max(slot, series_[k][1]);
  }
  values_["surface_deviation_growth"] = first > 0 ? second / first : 0.0;
  if (!out_dir_.empty()) {
    std::ofstream csv(csv_path("rest_series.csv"));
    csv << "time,max_surface_deviation,max_speed\n";
    for (const auto& row : series_) csv << row[0] << "," << row[1] << "," << row[2] << "\n";
  }
}

bool interpolate_at(const shepard_sampler& sampler, double px, double py, double& depth_out, double& u_out,
                    double& v_out) {
  const auto sm = sampler.at(px, py);
  if (!(sm.weight > 0)) return false;
  depth_out = sm.depth / sm.weight;
  u_out = sm.u / sm.weight;
  v_out = sm.v / sm.weight;
  return true;
}

void case_metrics::steady_flow(simulation& sim, double t, bool final) {
  const auto& r = case_.reference;
  const double g = case_.gravity, dx = case_.fluid.front().spacing, yc = 0.5 * (case_.y_min + case_.y_max);
  auto bed_at = [&](double x) { return case_.bed && case_.bed->profile != "file" ? bed_profile(*case_.bed, x, yc) : 0.0; };
  const bool uniform = r.type == "uniform_flow";
  const double q = uniform ? r.depth * r.velocity : r.discharge;
  // Bernoulli: the subcritical root d > d_c of q²/(2g d²) + d + b(x) = E, by bisection.
  const double d_out = r.downstream_depth, E = q * q / (2 * g * d_out * d_out) + d_out + bed_at(case_.x_max);
  const double d_crit = std::cbrt(q * q / g);
  auto exact = [&](double x) {
    if (uniform) return r.depth;
    double lo = d_crit, hi = std::max(E - bed_at(x), d_crit);
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (q * q / (2 * g * mid * mid) + mid + bed_at(x) - E > 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const auto n = static_cast<std::size_t>(std::floor((r.x_max - r.x_min) / dx)) + 1;
  double max_rel = 0, sum_rel = 0, sum_q = 0;
  std::vector<std::array<double, 5>> rows;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = r.x_min + static_cast<double>(k) * dx;
    double d = 0, u = 0, v = 0;
    const bool wet = interpolate_at(sampler_, x, yc, d, u, v);
    const double de = exact(x);
    const double rel = wet ? std::abs(d - de) / de : 1.0;
    max_rel = std::max(max_rel, rel);
    sum_rel += rel;
    sum_q += wet ? std::abs(u * d - q) / q : 1.0;
    rows.push_back({x, wet ? d : 0.0, de, wet ? u : 0.0, wet ? u * d : 0.0});
  }
  if (t >= r.after - 1e-9 && t > 0)
    values_["depth_max_rel_error"] = std::max(values_["depth_max_rel_error"], max_rel);
  if (!final) return;
  values_["depth_mean_rel_error"] = sum_rel / static_cast<double>(n);
  values_["discharge_mean_rel_error"] = sum_q / static_cast<double>(n);
  // Clumping at the inlet: nearest-neighbour distances near every inflow.
  auto& f = sim.world().set("fluid");
  auto x = f.get<position_x>();
  auto y = f.get<position_y>();
  double dmin = 1e300;
  for (const auto& b : case_.open_boundaries) {
    if (b.kind != "inflow") continue;
    std::vector<std::size_t> near;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double xi = (x[i] - b.x0) * b.nx + (y[i] - b.y0) * b.ny;
      if (xi >= 0 && xi < 5 * dx) near.push_back(i);
    }
    for (std::size_t a = 0; a < near.size(); ++a)
      for (std::size_t c = a + 1; c < near.size(); ++c)
        dmin = std::min(dmin, std::hypot(static_cast<double>(x[near[a]] - x[near[c]]),
                                         static_cast<double>(y[near[a]] - y[near[c]])));
  }
  if (dmin < 1e300) values_["inlet_min_spacing_ratio"] = dmin / dx;
  if (out_dir_.empty()) return;
  std::ofstream csv(csv_path("steady_profile.csv"));
  csv << "x,depth,exact_depth,u,discharge\n";
  for (const auto& row : rows) csv << row[0] << "," << row[1] << "," << row[2] << "," << row[3] << "," << row[4] << "\n";
}

void case_metrics::thacker(simulation& sim, double t, bool final) {
  const auto& r = case_.reference;
  analytic::thacker_solution ex;
  ex.h0 = r.height;
  ex.a = r.radius;
  ex.zeta = r.amplitude;
  ex.g = case_.gravity;
  ex.xc = r.centre_x;
  ex.yc = r.centre_y;
  double dc = 0, uc = 0, vc = 0;
  const bool ok = interpolate_at(sampler_, r.centre_x, r.centre_y, dc, uc, vc);
  double ue = 0, ve = 0;
  ex.velocity(t, ue, ve);
  const double de = ex.depth(r.centre_x, r.centre_y, t);
  const double rel = ok ? std::abs(dc - de) / de : 1.0;
  const double sperr = ok ? std::hypot(uc - ue, vc - ve) : std::hypot(ue, ve);
  // Plane fit of the surface over the wet interior.
  auto& f = sim.world().set("fluid");
  auto x = f.get<position_x>();
  auto y = f.get<position_y>();
  auto d = f.get<depth>();
  auto b = f.get<bed_elevation>();
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  double dmin = 1e300;
  std::size_t n = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    dmin = std::min(dmin, static_cast<double>(d[i]));
    if (d[i] < 0.05 * r.height) continue;
    const Eigen::Vector3d row(1.0, x[i] - r.centre_x, y[i] - r.centre_y);
    AtA += row * row.transpose();
    Atb += row * static_cast<double>(b[i] + d[i]);
    ++n;
  }
  double rms = 0;
  if (n >= 3) {
    const Eigen::Vector3d c = AtA.ldlt().solve(Atb);
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d[i] < 0.05 * r.height) continue;
      const double fit = c(0) + c(1) * (x[i] - r.centre_x) + c(2) * (y[i] - r.centre_y);
      rms += std::pow(static_cast<double>(b[i] + d[i]) - fit, 2);
    }
    rms = std::sqrt(rms / static_cast<double>(n));
  }
  series_.push_back({t, dc, de, uc, ue, vc, ve, rms});
  values_["centre_depth_max_relative_error"] = std::max(values_["centre_depth_max_relative_error"], rel);
  values_["centre_speed_max_error"] = std::max(values_["centre_speed_max_error"], sperr);
  values_["surface_plane_rms_residual"] = std::max(values_["surface_plane_rms_residual"], rms);
  values_["min_depth"] = values_.count("min_depth") ? std::min(values_["min_depth"], dmin) : dmin;
  if (final && !out_dir_.empty()) {
    std::ofstream csv(csv_path("centre_series.csv"));
    csv << "time,centre_depth,exact_centre_depth,centre_u,exact_u,centre_v,exact_v,surface_plane_rms_residual\n";
    for (const auto& row : series_)
      for (std::size_t k = 0; k < row.size(); ++k) csv << row[k] << (k + 1 < row.size() ? "," : "\n");
  }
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
