#pragma once
/// \file test_support.hpp
/// Helpers for backend-templated tests: the backends and thread counts each test runs under.

#include <cstdlib>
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

/// Every backend.
inline std::vector<engine::backend_kind> all_backends() {
  return {engine::backend_kind::serial, engine::backend_kind::openmp, engine::backend_kind::tbb};
}

}  // namespace swsph::test
