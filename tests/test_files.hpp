#pragma once
/// \file test_files.hpp
/// Whole-file helpers for tests: bytes (tests that corrupt checkpoints) and the cells of a CSV file.

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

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

/// The cells of each line of a CSV file (no quoting: the particle and gauge CSVs have none).
inline std::vector<std::vector<std::string>> read_csv_cells(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_bytes(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace swsph::test
