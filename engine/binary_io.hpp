#pragma once
/// \file binary_io.hpp
/// Raw binary read/write of trivially copyable values and strings, for checkpoints.

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "engine/error.hpp"

namespace swsph::engine {

/// Writes the bytes of `v`.
template <class T>
void put_binary(std::ostream& os, const T& v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

/// Reads a value written by put_binary.
template <class T>
T take_binary(std::istream& is) {
  T v{};
  is.read(reinterpret_cast<char*>(&v), sizeof(T));
  return v;
}

/// Writes a length-prefixed string.
inline void put_binary_string(std::ostream& os, const std::string& s) {
  put_binary<std::uint64_t>(os, s.size());
  os.write(s.data(), static_cast<std::streamsize>(s.size()));
}

/// Reads a string written by put_binary_string; throws lookup_error naming `what` on a corrupt length.
inline std::string take_binary_string(std::istream& is, const std::string& what) {
  const auto n = take_binary<std::uint64_t>(is);
  if (!is || n > (std::uint64_t(1) << 30)) throw lookup_error(what + ": corrupt string length");
  std::string s(n, '\0');
  is.read(s.data(), static_cast<std::streamsize>(n));
  return s;
}

/// Bytes left in `is` from its read position (seekable streams: files, string streams).
inline std::uint64_t remaining_binary(std::istream& is) {
  const auto here = is.tellg();
  if (here < 0) return 0;
  is.seekg(0, std::ios::end);
  const auto end = is.tellg();
  is.seekg(here);
  return end > here ? static_cast<std::uint64_t>(end - here) : 0;
}

/// Reads a u64 count and that many raw values; throws lookup_error naming `what` when the count exceeds
/// what is left in the stream (a corrupt count must never become a huge allocation).
template <class T>
std::vector<T> take_binary_vector(std::istream& is, const std::string& what) {
  const auto n = take_binary<std::uint64_t>(is);
  if (!is || n > remaining_binary(is) / sizeof(T))
    throw lookup_error(what + ": corrupt length " + std::to_string(n));
  std::vector<T> v(n);
  is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  return v;
}

}  // namespace swsph::engine
