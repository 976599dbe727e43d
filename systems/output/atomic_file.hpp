#pragma once
/// \file atomic_file.hpp
/// Crash-safe file output shared by the output writers: the content goes to `<path>.tmp`, which is renamed
/// over `path` only once it is complete, so a reader (or a killed run) sees the old file or the new one,
/// never a half-written one.

#include <functional>
#include <ostream>
#include <string>

namespace swsph::systems {

/// Writes `path` atomically: calls `write` on a binary stream to `<path>.tmp`, then renames it to `path`.
/// Throws engine::input_error naming the file if it cannot be opened, written or renamed; on any error
/// (including one thrown by `write`) the temporary file is removed and `path` is left untouched.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Shortest text that reads back as exactly `v` ("0.1", "2", "1e-07"); "nan"/"inf" for non-finite values.
std::string format_exact(double v);

}  // namespace swsph::systems
