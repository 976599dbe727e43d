/// \file checkpoint_io.cpp
/// The checkpoint container: header, CRC-checked sections, end marker (see checkpoint_io.hpp).

#include "engine/checkpoint_io.hpp"

#include <zlib.h>

#include <filesystem>

namespace swsph::engine {

namespace {
constexpr char magic[8] = {'S', 'W', 'S', 'P', 'H', 'C', 'K', 'P'};
constexpr char old_magic[8] = {'S', 'W', 'S', 'P', 'H', 'C', 'K', '1'};  // version 1 (no sections, no CRC)
constexpr std::uint32_t byte_order_mark = 0x01020304;
constexpr std::size_t header_size = 24;
constexpr std::size_t max_name = 255;
constexpr const char* end_name = "end";

std::uint32_t crc(std::uint32_t c, std::string_view bytes) {
  return static_cast<std::uint32_t>(
      crc32_z(c, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<z_size_t>(bytes.size())));
}
std::uint32_t crc(std::string_view bytes) { return crc(0, bytes); }

template <class T>
void append(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
T read_at(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
std::string real_name(std::uint32_t bytes) {
  return bytes == 4 ? "float" : bytes == 8 ? "double" : std::to_string(bytes) + "-byte real";
}
}  // namespace

std::string_view section_reader::take_bytes(std::size_t n) {
  if (n > remaining())
    fail("needs " + std::to_string(n) + " more bytes, " + std::to_string(remaining()) + " left");
  const std::string_view out(payload_.data() + pos_, n);
  pos_ += n;
  return out;
}

std::string section_reader::take_string(std::size_t max) {
  const auto n = take<std::uint64_t>();
  if (n > max) fail("string of " + std::to_string(n) + " characters (at most " + std::to_string(max) + ")");
  return std::string(take_bytes(static_cast<std::size_t>(n)));
}

std::uint64_t section_reader::take_count(std::size_t element_size) {
  const auto n = take<std::uint64_t>();
  if (element_size > 0 && n > remaining() / element_size)
    fail("a count of " + std::to_string(n) + " elements of " + std::to_string(element_size) + " bytes, but " +
         std::to_string(remaining()) + " bytes are left");
  return n;
}

void section_reader::expect_end() const {
  if (remaining() != 0) fail(std::to_string(remaining()) + " unread bytes at its end");
}

void section_reader::fail(const std::string& what) const {
  throw input_error("checkpoint '" + file_ + "', section '" + name_ + "': " + what);
}

checkpoint_writer::checkpoint_writer(std::string path, std::uint32_t real_size)
    : path_(std::move(path)), os_(path_, std::ios::binary | std::ios::trunc) {
  if (!os_) throw input_error("cannot write checkpoint '" + path_ + "'");
  std::string h(magic, sizeof magic);
  append(h, checkpoint_format_version);
  append(h, real_size);
  append(h, byte_order_mark);
  append(h, crc(h));
  os_.write(h.data(), static_cast<std::streamsize>(h.size()));
  check();
}

void checkpoint_writer::section(std::string_view name, std::initializer_list<std::string_view> parts) {
  if (name.empty() || name.size() > max_name)
    throw lookup_error("checkpoint section name '" + std::string(name) + "' is empty or too long");
  std::uint64_t size = 0;
  std::uint32_t payload_crc = 0;
  for (auto p : parts) {
    size += p.size();
    payload_crc = crc(payload_crc, p);
  }
  std::string h;
  append(h, static_cast<std::uint32_t>(name.size()));
  h.append(name);
  append(h, size);
  append(h, payload_crc);
  append(h, crc(h));
  os_.write(h.data(), static_cast<std::streamsize>(h.size()));
  for (auto p : parts) os_.write(p.data(), static_cast<std::streamsize>(p.size()));
  check();
  ++sections_;
}

void checkpoint_writer::finish() {
  const std::uint64_t n = sections_;
  section(end_name, {std::string_view(reinterpret_cast<const char*>(&n), sizeof n)});
  os_.flush();
  check();
  os_.close();
  if (!os_) throw input_error("error while closing checkpoint '" + path_ + "' (is the disk full?)");
}

void checkpoint_writer::check() {
  if (!os_) throw input_error("error while writing checkpoint '" + path_ + "' (is the disk full?)");
}

checkpoint_reader::checkpoint_reader(std::string path, std::uint32_t real_size) : path_(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec))
    throw input_error("checkpoint '" + path_ + "' does not exist or is not a file");
  size_ = std::filesystem::file_size(path_, ec);
  is_.open(path_, std::ios::binary);
  if (ec || !is_) throw input_error("checkpoint '" + path_ + "' cannot be read");
  char h[header_size];
  if (size_ < 8) fail("is not a swsph checkpoint (" + std::to_string(size_) + " bytes, shorter than the header)");
  read_exact(h, 8, "the header");
  if (std::memcmp(h, old_magic, 8) == 0)
    fail("was written by an older swsph (checkpoint format 1); this build reads format " +
         std::to_string(checkpoint_format_version) + ": restart it with the build that wrote it");
  if (std::memcmp(h, magic, 8) != 0) fail("is not a swsph checkpoint (no SWSPHCKP signature)");
  if (size_ < header_size) fail("is truncated inside its header");
  read_exact(h + 8, header_size - 8, "the header");
  if (read_at<std::uint32_t>(h + 20) != crc(std::string_view(h, 20))) fail("is corrupt: its header fails its checksum");
  if (read_at<std::uint32_t>(h + 16) != byte_order_mark) fail("was written on a machine of another byte order");
  const auto version = read_at<std::uint32_t>(h + 8);
  if (version != checkpoint_format_version)
    fail("has format version " + std::to_string(version) + "; this build reads version " +
         std::to_string(checkpoint_format_version) + ": restart it with the build that wrote it");
  const auto rs = read_at<std::uint32_t>(h + 12);
  if (rs != real_size)
    fail("was written by a build with real = " + real_name(rs) + "; this build has real = " + real_name(real_size) +
         " (SWSPH_REAL)");
}

void checkpoint_reader::read_exact(char* dst, std::size_t n, const std::string& what) {
  if (n > size_ - pos_)
    fail("is truncated: " + what + " needs " + std::to_string(n) + " bytes at offset " + std::to_string(pos_) +
         ", the file has " + std::to_string(size_ - pos_) + " left");
  is_.read(dst, static_cast<std::streamsize>(n));
  if (!is_) fail("could not be read at offset " + std::to_string(pos_));
  pos_ += n;
}

section_reader checkpoint_reader::next() {
  const auto at = std::to_string(pos_);
  char len_bytes[4];
  read_exact(len_bytes, 4, "the section header at offset " + at);
  const auto len = read_at<std::uint32_t>(len_bytes);
  if (len == 0 || len > max_name) fail("is corrupt: bad section name length " + std::to_string(len) + " at offset " + at);
  std::string h(len_bytes, 4);
  h.resize(4 + len + 16);
  read_exact(h.data() + 4, len + 16, "the section header at offset " + at);
  const std::string name = h.substr(4, len);
  const auto size = read_at<std::uint64_t>(h.data() + 4 + len);
  const auto payload_crc = read_at<std::uint32_t>(h.data() + 12 + len);
  if (read_at<std::uint32_t>(h.data() + 16 + len) != crc(std::string_view(h.data(), 16 + len)))
    fail("is corrupt: the section header at offset " + at + " fails its checksum");
  if (size > size_ - pos_)
    fail("is truncated: section '" + name + "' holds " + std::to_string(size) + " bytes, the file has " +
         std::to_string(size_ - pos_) + " left");
  std::string payload(static_cast<std::size_t>(size), '\0');
  read_exact(payload.data(), payload.size(), "section '" + name + "'");
  if (crc(payload) != payload_crc) fail("is corrupt: section '" + name + "' fails its checksum");
  ++sections_;
  return section_reader(path_, name, std::move(payload));
}

section_reader checkpoint_reader::next(std::string_view expected) {
  auto s = next();
  if (s.name() != expected)
    fail("holds section '" + s.name() + "' where '" + std::string(expected) +
         "' was expected (written for another case, build or set of plug-ins?)");
  return s;
}

void checkpoint_reader::finish() {
  const auto before = sections_;
  auto s = next(end_name);
  const auto n = s.take<std::uint64_t>();
  s.expect_end();
  if (n != before) fail("is corrupt: its end counts " + std::to_string(n) + " sections, " + std::to_string(before) + " were read");
  if (pos_ != size_) fail("has " + std::to_string(size_ - pos_) + " trailing bytes after its end section");
}

void checkpoint_reader::fail(const std::string& what) const { throw input_error("checkpoint '" + path_ + "' " + what); }

}  // namespace swsph::engine
