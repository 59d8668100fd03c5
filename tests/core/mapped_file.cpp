#include <btfx/core/mapped_file.hpp>

#include "../test_support.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#if defined(__unix__)
#include <sys/stat.h>
#endif

namespace {
std::string mapped_file_fixture(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const std::string path = btfx_test::data_path(name);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}
std::vector<std::uint8_t> mapped_file_bytes(const btfx::mapped_file& f) { return {f.data(), f.data() + f.size()}; }
}  // namespace

TEST_CASE("mapped_file maps a file, or reads it, with the same bytes either way", "[core][mapped_file]") {
  std::vector<std::uint8_t> bytes(200000);  // several pages and more than one read chunk
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t((i * 2654435761u) >> 24);
  const std::string path = mapped_file_fixture("mapped_file_bytes.bin", bytes);

  const btfx::mapped_file mapped(path);
  CHECK(mapped.mapped());
  CHECK(mapped_file_bytes(mapped) == bytes);
  const btfx::mapped_file read(path, btfx::file_access::read);
  CHECK_FALSE(read.mapped());
  CHECK(mapped_file_bytes(read) == bytes);

  SECTION("moves keep the bytes valid, mapped or read") {
    btfx::mapped_file a(path), b(path, btfx::file_access::read);
    btfx::mapped_file a2(std::move(a)), b2(std::move(b));
    CHECK(a.size() == 0);
    CHECK(mapped_file_bytes(a2) == bytes);
    CHECK(mapped_file_bytes(b2) == bytes);
    a2 = std::move(b2);
    CHECK_FALSE(a2.mapped());
    CHECK(mapped_file_bytes(a2) == bytes);
  }
  std::remove(path.c_str());
}

TEST_CASE("mapped_file: an empty file is an empty view; missing files and directories are errors",
          "[core][mapped_file]") {
  const std::string empty = mapped_file_fixture("mapped_file_empty.bin", {});
  for (auto access : {btfx::file_access::map, btfx::file_access::read}) {
    const btfx::mapped_file f(empty, access);
    CHECK(f.size() == 0);
  }
  std::remove(empty.c_str());
  const std::string missing = btfx_test::data_path("mapped_file_missing.bin");
  CHECK_THROWS_WITH(btfx::mapped_file(missing), Catch::Contains("cannot open '" + missing + "' for reading"));
  CHECK_THROWS_WITH(btfx::mapped_file("."), Catch::Contains("'.' is not a regular file"));
#if defined(__unix__)
  // A FIFO is refused at once, without waiting for a writer to open it.
  const std::string fifo = btfx_test::data_path("mapped_file_fifo");
  std::remove(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (auto access : {btfx::file_access::map, btfx::file_access::read})
    CHECK_THROWS_WITH(btfx::mapped_file(fifo, access), Catch::Contains("is not a regular file"));
  std::remove(fifo.c_str());
#endif
}
