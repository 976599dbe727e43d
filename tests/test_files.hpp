#pragma once
/// \file test_files.hpp
/// Whole-file byte helpers for tests that corrupt files (checkpoints).

#include <fstream>
#include <iterator>
#include <string>

namespace swsph::test {

/// The bytes of a file ("" if it cannot be read).
inline std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

/// Replaces a file by `bytes`.
inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace swsph::test
