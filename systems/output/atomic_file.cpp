/// \file atomic_file.cpp
/// Temporary-file-and-rename output, and exact number formatting, for the output writers.

#include "systems/output/atomic_file.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "engine/error.hpp"

namespace swsph::systems {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  std::error_code ignored;
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw engine::input_error("cannot open '" + tmp + "' for writing");
      write(out);
      out.flush();
      if (!out) throw engine::input_error("error while writing '" + tmp + "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw engine::input_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  } catch (...) {
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

std::string format_exact(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace swsph::systems
