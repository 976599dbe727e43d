#pragma once
/// \file pipeline.hpp
/// The pipeline is data: systems (nodes) and dependency edges *derived* from their declared accesses
/// (EnTT's organizer). Rules, applied in phase order (insertion order inside a phase):
///  - a writer of key K depends on the previous writer of K and on every reader of K since that writer;
///  - a reader of K depends on the previous writer of K;
///  - a structural system (barrier) depends on every node since the previous barrier, and every node after it
///    (up to the next barrier) depends on it; resource tracking restarts after a barrier (edges across it are
///    implied);
///  - `after(a, b)` adds b -> a (escape hatch).
/// A cycle (only possible through `after`), a duplicate name or an unknown name is a pipeline_error.
/// Schedulers turn a built pipeline into a plan; the pipeline itself knows no backend.

#include <memory>
#include <string>
#include <vector>

#include "engine/access.hpp"
#include "engine/system.hpp"

namespace swsph::engine {

/// A dependency edge and the keys that caused it.
struct pipeline_edge {
  std::size_t from;                  ///< predecessor node
  std::size_t to;                    ///< successor node
  std::vector<std::string> reasons;  ///< resource keys, "barrier:<set>" or "after"
};

/// Systems plus derived edges.
class pipeline {
 public:
  /// One node: the system and its declaration.
  struct node {
    std::unique_ptr<engine::system> sys;  ///< the system
    engine::access acc;                   ///< what it declared
  };

  /// Adds a system (its declare() is called now); throws pipeline_error on a duplicate name.
  engine::system& add(std::unique_ptr<engine::system> s);
  /// Constructs and adds a system of type S.
  template <class S, class... A>
  S& emplace(A&&... args) {
    auto p = std::make_unique<S>(std::forward<A>(args)...);
    S& ref = *p;
    add(std::move(p));
    return ref;
  }
  /// Removes a system by name (custom pipelines); throws pipeline_error if absent.
  void remove(const std::string& name);
  /// Forces `node` to run after `predecessor` (escape hatch).
  void after(const std::string& node, const std::string& predecessor);
  /// Orders the nodes by phase, derives the edges, checks for cycles. Call again after changes.
  void build();

  /// Whether build() ran since the last change.
  bool built() const { return built_; }
  /// Nodes in phase order (after build).
  const std::vector<node>& nodes() const { return nodes_; }
  /// Derived edges (after build), sorted by (from, to).
  const std::vector<pipeline_edge>& edges() const { return edges_; }
  /// A topological order of node indices (serial execution order).
  const std::vector<std::size_t>& order() const { return order_; }
  /// Predecessors of each node.
  const std::vector<std::vector<std::size_t>>& predecessors() const { return preds_; }
  /// Index of a node by name; throws pipeline_error if absent.
  std::size_t index_of(const std::string& name) const;
  /// Whether a node of that name exists.
  bool contains(const std::string& name) const;
  /// Graphviz DOT text: each node labelled with its name, phase and detail(), each edge with the keys that
  /// caused it.
  std::string dump_dot() const;
  /// The resolved schedule as text, one line per system (logged at start-up).
  std::string describe() const;

 private:
  std::vector<node> nodes_;
  std::vector<std::pair<std::string, std::string>> after_;
  std::vector<pipeline_edge> edges_;
  std::vector<std::size_t> order_;
  std::vector<std::vector<std::size_t>> preds_;
  bool built_ = false;
};

}  // namespace swsph::engine
