#pragma once
/// \file error.hpp
/// Exception types of the engine. Every message names the thing at fault (file, key, system, particle).

#include <stdexcept>
#include <string>

namespace swsph::engine {

/// Bad user input: a case file, a command-line value, a data file.
struct input_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The simulation reached an invalid state (NaN, negative depth); the message names particle, step, time.
struct simulation_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The run was asked to stop (SIGINT, SIGTERM) before it could start stepping; nothing is written.
struct interrupted_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A pipeline that cannot be scheduled: cycle, duplicate name, unknown `after` target.
struct pipeline_error : std::logic_error {
  using std::logic_error::logic_error;
};

/// A system touched a column or resource it did not declare.
struct access_error : std::logic_error {
  using std::logic_error::logic_error;
};

/// A missing or mistyped column, set or resource.
struct lookup_error : std::logic_error {
  using std::logic_error::logic_error;
};

}  // namespace swsph::engine
