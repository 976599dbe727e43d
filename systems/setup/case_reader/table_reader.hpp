#pragma once
/// \file table_reader.hpp
/// The strict reader of one TOML table of a case file (every key known, typed and range-checked; errors
/// name the file, the key and the expected form) and the small typed readers the table readers share.
/// Internal to the case reader (systems/setup/case_file.cpp and the per-table readers beside this file).

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>
#include <toml++/toml.h>

#include "engine/error.hpp"
#include "engine/real.hpp"
#include "systems/setup/case_reader/key_reference.hpp"

namespace swsph::systems::case_reader {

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
  bool has(const std::string& k) const {
    check_listed(k);
    return table_.contains(k);
  }
  /// Marks a key as known (read elsewhere).
  void mark(const std::string& k) { use(k); }
  /// An array of exactly `count` finite numbers.
  std::optional<std::vector<double>> numbers(const std::string& k, std::size_t count) {
    use(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    const std::string what = "an array of " + std::to_string(count) + " numbers";
    auto* arr = node->as_array();
    if (!arr || arr->size() != count) fail(k, what);
    std::vector<double> out;
    for (const auto& e : *arr) {
      auto d = e.value<double>();
      if (!d || !std::isfinite(*d)) fail(k, what);
      if (!fits_real(*d)) fail(k, what + ", got " + fmt(*d) + beyond_real);
      out.push_back(*d);
    }
    return out;
  }

  std::optional<double> number(const std::string& k, const std::string& expected = "a number") {
    use(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    double v;
    if (auto d = node->value_exact<double>()) v = *d;
    else if (auto i = node->value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else fail(k, expected + ", got " + type_name(*node));
    if (!std::isfinite(v)) fail(k, expected + ", got a non-finite value");
    if (!fits_real(v)) fail(k, expected + ", got " + fmt(v) + beyond_real);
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
    use(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    auto i = node->value_exact<std::int64_t>();
    if (!i) fail(k, expected + ", got " + type_name(*node));
    return *i;
  }
  std::optional<std::string> text(const std::string& k) {
    use(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    auto s = node->value_exact<std::string>();
    if (!s) fail(k, "a string, got " + type_name(*node));
    return *s;
  }
  /// A rectangle from the required keys x = [min, max] and, in 2-D, y = [min, max] (y spans [-1, 1] in 1-D):
  /// (x_min, x_max, y_min, y_max).
  std::tuple<double, double, double, double> rectangle(bool two_d) {
    auto x = range("x");
    if (!x) fail("x", "an array [min, max] (the key is missing)");
    std::pair<double, double> y{-1, 1};
    if (two_d) {
      auto yr = range("y");
      if (!yr) fail("y", "an array [min, max] (the key is missing)");
      y = *yr;
    }
    return {x->first, x->second, y.first, y.second};
  }

  /// A two-number array [a, b] with a < b (or a <= b if `allow_equal`).
  std::optional<std::pair<double, double>> range(const std::string& k, bool allow_equal = false) {
    use(k);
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
      if (!fits_real(v[i])) fail(k, what + ", got " + fmt(v[i]) + beyond_real);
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

  /// Whether a finite number stays finite as the build's `real` (a float build holds |v| <= 3.4e38; in a
  /// double build every finite number does). Compared, not converted: a double beyond float's range cast to
  /// float is undefined behaviour, and in practice inf, which the setup then met as an internal error.
  static bool fits_real(double v) { return std::abs(v) <= static_cast<double>(std::numeric_limits<real>::max()); }
  static constexpr const char* beyond_real = " (beyond the range of this build's real type)";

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
  /// A reader may ask only for keys of the key table (key_reference.hpp): the reference cannot drift.
  void check_listed(const std::string& k) const {
    if (!find_case_key(prefix_, k))
      throw std::logic_error("case reader: key '" + key(k) + "' is read but not in the key table "
                             "(systems/setup/case_reader/key_reference.cpp)");
  }
  void use(const std::string& k) {
    check_listed(k);
    used_.insert(k);
  }

  const std::string& file_;
  std::string prefix_;
  const toml::table& table_;
  std::set<std::string> used_;
};

/// Reads the numbers of a surface specification: a number or an array of `want` numbers.
std::vector<double> read_surface(table_reader& t, const toml::table& tab, std::size_t want);
/// A boolean key (`fallback` when absent).
bool read_bool(table_reader& t, const toml::table& tab, const std::string& k, bool fallback);
/// An integer key in [min, 1e9] (`fallback` when absent).
int read_count(table_reader& t, const std::string& k, int fallback, int min);
/// A number >= 0 (`fallback` when absent).
double read_nonneg(table_reader& t, const std::string& k, double fallback);
/// A required data file name `k`, resolved against the case file's folder; it must exist (`what` says what it
/// holds, for the message when the key is missing).
std::string read_data_file(table_reader& t, const std::string& case_path, const std::string& k, const std::string& what);
/// A required point [x, y].
std::pair<double, double> read_point(table_reader& t, const std::string& k);
/// A snake_case name (a-z, 0-9, _), as gauges, probes and plug-ins are named.
bool snake_case(const std::string& s);
/// An array of strings (`what` names its elements in messages).
std::vector<std::string> read_strings(table_reader& t, const toml::table& tab, const std::string& k,
                                      const std::string& what);
/// Applies one "a.b.c=value" override (`--set`) to the parsed document.
void apply_override(toml::table& root, const std::string& file, const std::string& ov);

}  // namespace swsph::systems::case_reader
