/// \file cell_sort.cpp
/// Cell sort with count and displacement triggers.

#include "systems/cell_sort/cell_sort.hpp"

#include <algorithm>

#include "components/particle.hpp"
#include "engine/binary_io.hpp"
#include "engine/error.hpp"
#include "engine/scratch.hpp"
#include "engine/step_context.hpp"

namespace swsph::systems {

namespace {
/// The displacement baseline: the coordinates at the last sort or structural change.
template <class S>
void keep_baseline(S& st, std::span<const real> x, std::span<const real> y) {
  engine::assign_keeping_room(st.x0, x);
  engine::assign_keeping_room(st.y0, y);
}
}  // namespace

cell_sort::cell_sort(std::vector<std::string> sets, real support, cell_sort_policy policy)
    : sets_(std::move(sets)), support_(support), policy_(policy), state_(sets_.size()), sorts_(sets_.size(), 0) {}

void cell_sort::declare(engine::access& a) const {
  for (const auto& s : sets_) a.structural(s);
  a.write_resource(engine::scratch_resource);
}

void cell_sort::attach(engine::world& w) {
  if (!w.has(engine::scratch_resource)) w.emplace<engine::scratch>(engine::scratch_resource);
}

void cell_sort::run(engine::step_context& ctx) {
  using namespace components;
  auto& par = ctx.par();
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    if (!ctx.has_set(sets_[k])) continue;
    auto& store = ctx.structural(sets_[k]);
    auto& st = state_[k];
    const std::size_t n = store.size();
    if (n == 0) continue;
    auto x = store.get<position_x>();
    auto y = store.get<position_y>();
    bool due = !st.sorted;
    if (!due && store.epoch() != st.epoch) {
      // Rows created since the last sort (their ids are the newest); erasures keep the order.
      auto ids = store.ids();
      const std::uint64_t from = st.next_id;
      const std::size_t fresh = engine::parallel_reduce(
          par, n, std::size_t(0), [&](std::size_t i) { return std::size_t(ids[i] >= from); },
          [](std::size_t a, std::size_t b) { return a + b; });
      due = policy_.new_fraction <= 0 || static_cast<double>(fresh) > policy_.new_fraction * static_cast<double>(n);
      if (!due) {
        // Rows moved: the displacement baseline restarts from here.
        st.epoch = store.epoch();
        keep_baseline(st, x, y);
      }
    }
    ++st.steps_since;
    if (!due && policy_.every_steps > 0 && st.steps_since >= policy_.every_steps) due = true;
    // A baseline of another length than the set only comes from a foreign checkpoint: sort afresh.
    if (!due && (st.x0.size() != n || st.y0.size() != n)) due = true;
    if (!due && policy_.displacement_fraction > 0) {
      const real lim = static_cast<real>(policy_.displacement_fraction) * st.cell;
      const real d2 = engine::parallel_reduce(
          par, n, real(0),
          [&](std::size_t i) {
            const real dx = x[i] - st.x0[i], dy = y[i] - st.y0[i];
            return dx * dx + dy * dy;
          },
          [](real a, real b) { return std::max(a, b); });
      due = d2 > lim * lim;
    }
    if (!due) continue;
    real hmax = 0;
    if (store.has(smoothing_length::label)) {
      auto h = store.get<smoothing_length>();
      hmax = engine::parallel_reduce(
          par, n, real(0), [&](std::size_t i) { return h[i]; }, [](real a, real b) { return std::max(a, b); });
    }
    {
      // The grid lives for this sort only: its arrays come from the pool's slots, where the neighbour search
      // takes them next.
      auto& pool = ctx.write_resource<engine::scratch>(engine::scratch_resource);
      engine::cell_grid grid;
      grid.borrow(pool);
      grid.build(x, y, hmax > 0 ? support_ * hmax : real(1), par, "set '" + sets_[k] + "'");
      // The columns go through a work vector of reals (slot 0, which the search's coordinate copies keep
      // at the set's size), in parallel.
      engine::scratch_vector<real> buffer(&pool, 0);
      store.reorder(grid.order(), buffer.v, par);
      st.cell = grid.cell_size();
      grid.give_back(pool);
    }
    st.sorted = true;
    st.epoch = store.epoch();
    st.steps_since = 0;
    st.next_id = store.next_id();
    keep_baseline(st, x, y);
    ++sorts_[k];
    ctx.report("cell_sorts", 1.0);
  }
}

std::size_t cell_sort::held_bytes() const {
  std::size_t b = 0;
  for (const auto& st : state_) b += (st.x0.capacity() + st.y0.capacity()) * sizeof(real);
  return b;
}

namespace {
template <class T>
void put(std::ostream& os, const T& v) {
  engine::put_binary(os, v);
}
template <class T>
void take(std::istream& is, T& v) {
  v = engine::take_binary<T>(is);
}
void put_vec(std::ostream& os, const std::vector<real>& v) {
  put<std::uint64_t>(os, v.size());
  os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(real)));
}
void take_vec(std::istream& is, std::vector<real>& v) { v = engine::take_binary_vector<real>(is, "cell_sort state"); }
}  // namespace

void cell_sort::save_state(std::ostream& os) const {
  put<std::uint64_t>(os, state_.size());
  for (const auto& st : state_) {
    put<std::uint8_t>(os, st.sorted);
    put(os, st.epoch);
    put(os, st.steps_since);
    put(os, st.cell);
    put(os, st.next_id);
    put_vec(os, st.x0);
    put_vec(os, st.y0);
  }
}

void cell_sort::load_state(std::istream& is) {
  std::uint64_t n = 0;
  take(is, n);
  if (n != state_.size()) throw engine::lookup_error("checkpoint: cell_sort state for another set of particle sets");
  for (auto& st : state_) {
    std::uint8_t sorted = 0;
    take(is, sorted);
    st.sorted = sorted != 0;
    take(is, st.epoch);
    take(is, st.steps_since);
    take(is, st.cell);
    take(is, st.next_id);
    take_vec(is, st.x0);
    take_vec(is, st.y0);
  }
}

}  // namespace swsph::systems
