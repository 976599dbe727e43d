// Proves that the checkpoint container round-trips its sections and that every single-byte change, every
// truncation and any trailing byte of a container file is an input_error naming the file, never a crash.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "engine/checkpoint_io.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

using namespace swsph;

namespace {
void write_sample(const std::string& p) {
  engine::checkpoint_writer w(p, 8);
  engine::section_builder a;
  a.put<std::uint32_t>(7).put_string("hello").put_vector(std::vector<double>{1.5, 2.5, 3.5});
  w.section("first", a);
  const std::string raw(100, 'x');
  w.section("second/raw", {std::string_view(raw).substr(0, 40), std::string_view(raw).substr(40)});
  w.finish();
}
// Reads the sample back completely, checking its contents.
void read_sample(const std::string& p) {
  engine::checkpoint_reader r(p, 8);
  auto a = r.next("first");
  CHECK(a.take<std::uint32_t>() == 7);
  CHECK(a.take_string() == "hello");
  CHECK(a.take_vector<double>() == std::vector<double>{1.5, 2.5, 3.5});
  a.expect_end();
  auto b = r.next("second/raw");
  CHECK(b.payload() == std::string(100, 'x'));
  r.finish();
}
}  // namespace

TEST_CASE("sections round-trip and reads are bounds-checked") {
  const std::string p = "test_checkpoint_io_sample.bin";
  write_sample(p);
  read_sample(p);
  engine::checkpoint_reader r(p, 8);
  auto a = r.next("first");
  (void)a.take<std::uint32_t>();
  CHECK_THROWS_WITH_AS(a.take_string(3), doctest::Contains("section 'first': string of 5 characters"),
                       engine::input_error);
  auto b = r.next();
  CHECK_THROWS_WITH_AS(b.take_count(8), doctest::Contains("elements of 8 bytes"), engine::input_error);
  CHECK_THROWS_WITH_AS(r.next("more"), doctest::Contains("holds section 'end' where 'more' was expected"), engine::input_error);
  CHECK_THROWS_WITH_AS((void)engine::checkpoint_reader(p, 4), doctest::Contains("real = double; this build has real = float"),
                       engine::input_error);
  std::remove(p.c_str());
}

TEST_CASE("every changed byte, truncation and trailing byte is a clear error") {
  const std::string p = "test_checkpoint_io_corrupt.bin";
  write_sample(p);
  const std::string good = test::read_bytes(p);
  auto rejected = [&](const std::string& bytes) {
    test::write_bytes(p, bytes);
    const auto msg = test::message_of<engine::input_error>([&] { read_sample(p); });
    return msg.find("checkpoint '" + p + "'") != std::string::npos;
  };
  for (std::size_t k = 0; k < good.size(); ++k) {
    CAPTURE(k);
    for (unsigned char flip : {0x01, 0x80, 0xff}) {
      std::string bad = good;
      bad[k] = static_cast<char>(bad[k] ^ flip);
      CHECK(rejected(bad));
    }
  }
  for (std::size_t n = 0; n < good.size(); ++n) {
    CAPTURE(n);
    CHECK(rejected(good.substr(0, n)));
  }
  CHECK(rejected(good + good));
  CHECK(rejected(good + '\0'));
  test::write_bytes(p, good);
  read_sample(p);
  std::remove(p.c_str());
}
