/// \file case_file.cpp
/// Strict case-file reader.

#include "systems/setup/case_file.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "engine/error.hpp"
#include "systems/kernels/kernels.hpp"

namespace swsph::systems {

namespace {

using engine::input_error;

/// Reads one table, remembering which keys were used so leftovers are reported as unknown.
class table_reader {
 public:
  table_reader(const std::string& file, std::string prefix, const toml::table& t)
      : file_(file), prefix_(std::move(prefix)), table_(t) {}

  std::string key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  [[noreturn]] void fail(const std::string& k, const std::string& expected) const {
    throw input_error(file_ + ": key '" + key(k) + "': expected " + expected);
  }
  bool has(const std::string& k) const { return table_.contains(k); }
  /// Marks a key as known (read elsewhere).
  void mark(const std::string& k) { used_.insert(k); }
  /// An array of exactly `count` finite numbers.
  std::optional<std::vector<double>> numbers(const std::string& k, std::size_t count) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    const std::string what = "an array of " + std::to_string(count) + " numbers";
    auto* arr = node->as_array();
    if (!arr || arr->size() != count) fail(k, what);
    std::vector<double> out;
    for (const auto& e : *arr) {
      auto d = e.value<double>();
      if (!d || !std::isfinite(*d)) fail(k, what);
      out.push_back(*d);
    }
    return out;
  }

  std::optional<double> number(const std::string& k, const std::string& expected = "a number") {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    double v;
    if (auto d = node->value_exact<double>()) v = *d;
    else if (auto i = node->value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else fail(k, expected + ", got " + type_name(*node));
    if (!std::isfinite(v)) fail(k, expected + ", got a non-finite value");
    return v;
  }
  double required_number(const std::string& k, const std::string& expected) {
    auto v = number(k, expected);
    if (!v) fail(k, expected + " (the key is missing)");
    return *v;
  }
  double positive(const std::string& k, std::optional<double> fallback = std::nullopt) {
    auto v = number(k, "a number > 0");
    if (!v) {
      if (fallback) return *fallback;
      fail(k, "a number > 0 (the key is missing)");
    }
    if (!(*v > 0)) fail(k, "a number > 0, got " + fmt(*v));
    return *v;
  }
  std::optional<std::int64_t> integer(const std::string& k, const std::string& expected) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    auto i = node->value_exact<std::int64_t>();
    if (!i) fail(k, expected + ", got " + type_name(*node));
    return *i;
  }
  std::optional<std::string> text(const std::string& k) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    auto s = node->value_exact<std::string>();
    if (!s) fail(k, "a string, got " + type_name(*node));
    return *s;
  }
  /// A two-number array [a, b] with a < b (or a <= b if `allow_equal`).
  std::optional<std::pair<double, double>> range(const std::string& k, bool allow_equal = false) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    const std::string what = allow_equal ? "an array [min, max] of two numbers with min <= max"
                                         : "an array [min, max] of two numbers with min < max";
    auto* arr = node->as_array();
    if (!arr || arr->size() != 2) fail(k, what);
    double v[2];
    for (int i = 0; i < 2; ++i) {
      const auto& e = (*arr)[static_cast<std::size_t>(i)];
      if (auto d = e.value_exact<double>()) v[i] = *d;
      else if (auto n = e.value_exact<std::int64_t>()) v[i] = static_cast<double>(*n);
      else fail(k, what);
      if (!std::isfinite(v[i])) fail(k, what);
    }
    if (allow_equal ? v[0] > v[1] : v[0] >= v[1]) fail(k, what + ", got [" + fmt(v[0]) + ", " + fmt(v[1]) + "]");
    return std::pair{v[0], v[1]};
  }
  /// Rejects keys that were never asked for.
  void finish() const {
    for (const auto& [k, v] : table_)
      if (!used_.count(std::string(k.str())))
        throw input_error(file_ + ": unknown key '" + key(std::string(k.str())) + "'");
  }

  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }

 private:
  const std::string& file_;
  std::string prefix_;
  const toml::table& table_;
  std::set<std::string> used_;
};

/// Applies one "a.b.c=value" override to the parsed document.
void apply_override(toml::table& root, const std::string& file, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw input_error("--set '" + ov + "': expected table.key=value");
  const std::string path = ov.substr(0, eq), text = ov.substr(eq + 1);
  toml::table* table = &root;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    if (dot == std::string::npos) break;
    const std::string part = path.substr(start, dot - start);
    auto* sub = table->get(part);
    if (!sub) {
      table->insert(part, toml::table{});
      sub = table->get(part);
    }
    if (!sub->is_table())
      throw input_error(file + ": --set '" + ov + "': '" + part + "' is not a table (arrays of tables cannot be set)");
    table = sub->as_table();
    start = dot + 1;
  }
  const std::string leaf = path.substr(start);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert("v", text);  // not TOML: a bare string such as lax_friedrichs
  }
  table->insert_or_assign(leaf, *parsed.get("v"));
}

}  // namespace

case_config load_case(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw input_error("case file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw input_error("case file '" + path + "' is a directory, not a case.toml");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": TOML syntax error: "
       << e.description();
    throw input_error(os.str());
  }
  for (const auto& ov : overrides) apply_override(root, path, ov);

  case_config c;
  c.path = path;
  table_reader top(path, "", root);
  auto section = [&](const std::string& name, bool required) -> const toml::table* {
    auto* node = root.get(name);
    if (!node) {
      if (required) throw input_error(path + ": missing table [" + name + "]");
      return nullptr;
    }
    if (!node->is_table()) throw input_error(path + ": '" + name + "' must be a table [" + name + "]");
    return node->as_table();
  };
  // Mark the known top-level tables as used.
  for (const char* k : {"case", "domain", "time", "numerics", "fluid"}) top.mark(k);

  {
    table_reader t(path, "case", *section("case", true));
    c.name = t.text("name").value_or("");
    if (c.name.empty()) t.fail("name", "a non-empty string");
    c.description = t.text("description").value_or("");
    auto dim = t.integer("dimension", "1 or 2");
    if (!dim) t.fail("dimension", "1 or 2 (the key is missing)");
    if (*dim != 1 && *dim != 2) t.fail("dimension", "1 or 2, got " + std::to_string(*dim));
    c.dimension = static_cast<int>(*dim);
    t.finish();
  }
  {
    table_reader t(path, "domain", *section("domain", true));
    auto x = t.range("x");
    if (!x) t.fail("x", "an array [min, max] (the key is missing)");
    std::tie(c.x_min, c.x_max) = *x;
    auto y = t.range("y", c.dimension == 1);
    if (c.dimension == 2 && !y) t.fail("y", "an array [min, max] (the key is missing; dimension = 2)");
    if (y) std::tie(c.y_min, c.y_max) = *y;
    if (c.dimension == 1 && (c.y_min != 0 || c.y_max != 0)) t.fail("y", "[0, 0] or nothing in a 1-D case");
    t.finish();
  }
  {
    table_reader t(path, "time", *section("time", true));
    c.t_end = t.positive("end");
    c.output_interval = t.positive("output_interval", c.t_end);
    t.finish();
  }
  if (auto* n = section("numerics", false)) {
    table_reader t(path, "numerics", *n);
    if (auto k = t.text("kernel")) {
      try {
        (void)kernel_from_name(*k);
      } catch (const std::invalid_argument& e) {
        t.fail("kernel", std::string("a kernel name: ") + e.what());
      }
      c.kernel = *k;
    }
    c.h_over_dx = t.positive("h_over_dx", 1.2);
    if (auto s = t.integer("sort_every", "an integer >= 0")) {
      if (*s < 0) t.fail("sort_every", "an integer >= 0, got " + std::to_string(*s));
      c.sort_every = static_cast<int>(*s);
    }
    if (auto d = t.number("sort_displacement", "a number >= 0")) {
      if (*d < 0) t.fail("sort_displacement", "a number >= 0, got " + table_reader::fmt(*d));
      c.sort_displacement = *d;
    }
    t.finish();
  }
  {
    auto* node = root.get("fluid");
    if (!node) throw input_error(path + ": missing [[fluid]] blocks");
    auto* arr = node->as_array();
    if (!arr || !arr->is_array_of_tables() || arr->empty())
      throw input_error(path + ": 'fluid' must be one or more [[fluid]] tables");
    for (std::size_t b = 0; b < arr->size(); ++b) {
      table_reader t(path, "fluid[" + std::to_string(b) + "]", *(*arr)[b].as_table());
      fluid_block f;
      auto x = t.range("x");
      if (!x) t.fail("x", "an array [min, max] (the key is missing)");
      std::tie(f.x_min, f.x_max) = *x;
      if (c.dimension == 2) {
        auto y = t.range("y");
        if (!y) t.fail("y", "an array [min, max] (the key is missing; dimension = 2)");
        std::tie(f.y_min, f.y_max) = *y;
      } else if (t.has("y")) {
        t.fail("y", "nothing in a 1-D case");
      }
      f.spacing = t.positive("spacing");
      f.depth = t.number("depth", "a depth in m (>= 0)");
      f.surface = t.number("surface", "a surface elevation in m");
      if (f.depth && f.surface) t.fail("depth", "either depth or surface, not both");
      if (!f.depth && !f.surface) t.fail("depth", "a depth (or a surface elevation) (both keys are missing)");
      if (f.depth && *f.depth < 0) t.fail("depth", "a depth >= 0, got " + table_reader::fmt(*f.depth));
      if (auto vel = t.numbers("velocity", static_cast<std::size_t>(c.dimension))) {
        f.u = (*vel)[0];
        f.v = c.dimension == 2 ? (*vel)[1] : 0.0;
      }
      t.finish();
      const double eps = 1e-9 * std::max(1.0, std::abs(c.x_max - c.x_min));
      if (f.x_min < c.x_min - eps || f.x_max > c.x_max + eps ||
          (c.dimension == 2 && (f.y_min < c.y_min - eps || f.y_max > c.y_max + eps)))
        throw input_error(path + ": fluid[" + std::to_string(b) + "] lies (partly) outside the [domain]");
      c.fluid.push_back(f);
    }
  }
  top.finish();
  return c;
}

}  // namespace swsph::systems
