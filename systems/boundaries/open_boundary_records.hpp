#pragma once
/// \file open_boundary_records.hpp
/// The fluid particles an open-boundary system reads near its boundaries, as records (copies of a few columns
/// and the id), listed in an order that neither the store's order nor the rank count changes where the
/// canonical order asks for it (numerics.canonical_order, always on over several MPI ranks): every rank's records
/// are gathered to every rank (one all_gather, in rank order) and sorted by particle id, so each rank holds the
/// list one rank holds, with the same bits. Without the canonical order (one rank) the list stays in store
/// order, as the systems read the columns before (their round-off follows the store's order).

#include <algorithm>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/comm.hpp"

namespace swsph::systems {

/// Orders `records` (trivially copyable, each with a unique `id`) as the file comment says: with `comm` (a
/// distributed run; collective) every rank's records in id order, else with `canonical` this rank's in id order,
/// else untouched.
template <class Record>
void order_records(std::vector<Record>& records, bool canonical, engine::communicator* comm) {
  static_assert(std::is_trivially_copyable_v<Record>, "records travel as bytes");
  if (comm) {
    std::string mine(records.size() * sizeof(Record), '\0');
    if (!records.empty()) std::memcpy(mine.data(), records.data(), mine.size());
    records.clear();
    for (const auto& bytes : comm->all_gather_bytes(mine)) {
      const std::size_t first = records.size(), n = bytes.size() / sizeof(Record);
      records.resize(first + n);
      if (n) std::memcpy(records.data() + first, bytes.data(), n * sizeof(Record));
    }
  }
  if (canonical || comm)
    std::sort(records.begin(), records.end(), [](const Record& a, const Record& b) { return a.id < b.id; });
}

}  // namespace swsph::systems
