/// \file access.cpp
/// Access declarations: merging and permission checks.

#include "engine/access.hpp"

namespace swsph::engine {

access& access::add(std::string key, access_mode mode) {
  for (auto& e : entries_)
    if (e.key == key) {
      if (mode == access_mode::write) e.mode = access_mode::write;
      return *this;
    }
  entries_.push_back({std::move(key), mode});
  return *this;
}

bool access::structural_covers(std::string_view key) const {
  for (const auto& s : structural_sets_)
    if (key.size() > s.size() && key.substr(0, s.size()) == s && key[s.size()] == '/') return true;
  return false;
}

bool access::may_read(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.key == key) return true;
  return structural_covers(key);
}

bool access::may_write(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.key == key) return e.mode == access_mode::write;
  return structural_covers(key);
}

}  // namespace swsph::engine
