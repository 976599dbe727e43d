#pragma once
/// \file test_support.hpp
/// Helpers for backend-templated tests: the backends and thread counts each test runs under.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/parallel.hpp"

namespace swsph::test {

/// Threads for this test process: SWSPH_TEST_THREADS (set by ctest to 1 or 2), default 2.
inline int test_threads() {
  const char* v = std::getenv("SWSPH_TEST_THREADS");
  const int n = v ? std::atoi(v) : 2;
  return n > 0 ? n : 1;
}

/// The message of the exception of type E that f() throws, or "" if it throws none.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

/// A fresh, empty directory for one test case (under the system's temporary directory, named after the
/// test process and `name`), removed at the end of it.
struct scratch_dir {
  std::filesystem::path path;
  explicit scratch_dir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("swsph_test_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;
  std::filesystem::path operator/(const std::string& file) const { return path / file; }
};

/// The whole content of file `p` ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Every backend.
inline std::vector<engine::backend_kind> all_backends() {
  return {engine::backend_kind::serial, engine::backend_kind::openmp, engine::backend_kind::tbb};
}

}  // namespace swsph::test
