/// \file pipeline.cpp
/// Edge derivation from access declarations, cycle check, DOT dump.

#include "engine/pipeline.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <queue>
#include <sstream>

#include "engine/error.hpp"

namespace swsph::engine {

engine::system& pipeline::add(std::unique_ptr<engine::system> s) {
  if (!s) throw pipeline_error("pipeline: null system");
  if (contains(s->name())) throw pipeline_error("pipeline: two systems named '" + s->name() + "'");
  node n{std::move(s), {}};
  n.sys->declare(n.acc);
  nodes_.push_back(std::move(n));
  built_ = false;
  return *nodes_.back().sys;
}

void pipeline::remove(const std::string& name) {
  const auto i = index_of(name);
  nodes_.erase(nodes_.begin() + static_cast<std::ptrdiff_t>(i));
  std::erase_if(after_, [&](const auto& a) { return a.first == name || a.second == name; });
  built_ = false;
}

void pipeline::after(const std::string& node, const std::string& predecessor) {
  after_.emplace_back(node, predecessor);
  built_ = false;
}

bool pipeline::contains(const std::string& name) const {
  return std::any_of(nodes_.begin(), nodes_.end(), [&](const node& n) { return n.sys->name() == name; });
}

std::size_t pipeline::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].sys->name() == name) return i;
  throw pipeline_error("pipeline: no system named '" + name + "'");
}

void pipeline::build() {
  std::stable_sort(nodes_.begin(), nodes_.end(), [](const node& a, const node& b) {
    return static_cast<int>(a.sys->phase()) < static_cast<int>(b.sys->phase());
  });
  const std::size_t n = nodes_.size();
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::string>> edge_map;
  auto add_edge = [&](std::size_t from, std::size_t to, const std::string& why) {
    if (from == to) return;
    auto& r = edge_map[{from, to}];
    if (std::find(r.begin(), r.end(), why) == r.end()) r.push_back(why);
  };

  struct key_state {
    std::optional<std::size_t> writer;
    std::vector<std::size_t> readers;
  };
  std::map<std::string, key_state> keys;
  std::optional<std::size_t> barrier;
  std::string barrier_label;
  std::vector<std::size_t> segment;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& acc = nodes_[k].acc;
    if (acc.is_structural()) {
      std::string label = "barrier:";
      for (std::size_t s = 0; s < acc.structural_sets().size(); ++s)
        label += (s ? "," : "") + acc.structural_sets()[s];
      if (segment.empty() && barrier) add_edge(*barrier, k, barrier_label);
      for (auto p : segment) add_edge(p, k, label);
      keys.clear();
      segment.clear();
      barrier = k;
      barrier_label = label;
      continue;
    }
    if (barrier) add_edge(*barrier, k, barrier_label);
    for (const auto& e : acc.entries()) {
      auto& st = keys[e.key];
      if (e.mode == access_mode::write) {
        if (st.writer) add_edge(*st.writer, k, e.key);
        for (auto r : st.readers) add_edge(r, k, e.key);
        st.writer = k;
        st.readers.clear();
      } else {
        if (st.writer) add_edge(*st.writer, k, e.key);
        st.readers.push_back(k);
      }
    }
    segment.push_back(k);
  }
  for (const auto& [node_name, pred_name] : after_) {
    const auto to = index_of(node_name), from = index_of(pred_name);
    if (to == from) throw pipeline_error("pipeline: system '" + node_name + "' cannot run after itself");
    add_edge(from, to, "after");
  }

  edges_.clear();
  preds_.assign(n, {});
  std::vector<std::vector<std::size_t>> succ(n);
  std::vector<std::size_t> indeg(n, 0);
  for (auto& [ft, why] : edge_map) {
    edges_.push_back({ft.first, ft.second, why});
    preds_[ft.second].push_back(ft.first);
    succ[ft.first].push_back(ft.second);
    ++indeg[ft.second];
  }
  // Kahn's algorithm, ties broken by phase order, so the serial order is the phase order when possible.
  std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
  for (std::size_t k = 0; k < n; ++k)
    if (!indeg[k]) ready.push(k);
  order_.clear();
  while (!ready.empty()) {
    const auto k = ready.top();
    ready.pop();
    order_.push_back(k);
    for (auto s : succ[k])
      if (--indeg[s] == 0) ready.push(s);
  }
  if (order_.size() != n) {
    std::string cyc;
    for (std::size_t k = 0; k < n; ++k)
      if (indeg[k]) cyc += (cyc.empty() ? "" : ", ") + nodes_[k].sys->name();
    throw pipeline_error("pipeline: dependency cycle among systems: " + cyc +
                         " (check the after() constraints against the declared reads/writes)");
  }
  built_ = true;
}

std::string pipeline::dump_dot() const {
  std::ostringstream os;
  os << "digraph swsph_pipeline {\n  rankdir=TB;\n  node [shape=box, fontname=\"monospace\"];\n";
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const auto& s = *nodes_[k].sys;
    std::string detail = s.detail();
    std::erase(detail, '"');
    os << "  n" << k << " [label=\"" << s.name() << "\\n[" << phase_name(s.phase()) << "]"
       << (detail.empty() ? "" : "\\n" + detail) << "\""
       << (nodes_[k].acc.is_structural() ? ", style=filled, fillcolor=\"#ffe0a0\"" : "") << "];\n";
  }
  for (const auto& e : edges_) {
    os << "  n" << e.from << " -> n" << e.to << " [label=\"";
    for (std::size_t r = 0; r < e.reasons.size(); ++r) os << (r ? "\\n" : "") << e.reasons[r];
    os << "\"];\n";
  }
  os << "}\n";
  return os.str();
}

std::string pipeline::describe() const {
  std::ostringstream os;
  std::size_t pos = 0;
  for (auto k : order_) {
    const auto& s = *nodes_[k].sys;
    const std::string detail = s.detail();
    os << ++pos << ". " << s.name() << (detail.empty() ? "" : " (" + detail + ")") << " [" << phase_name(s.phase())
       << ", " << timing_group_name(s.group())
       << (nodes_[k].acc.is_structural() ? ", barrier" : "") << "]";
    if (!preds_[k].empty()) {
      os << " after ";
      for (std::size_t p = 0; p < preds_[k].size(); ++p)
        os << (p ? ", " : "") << nodes_[preds_[k][p]].sys->name();
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace swsph::engine
