#include <btfx/core/atomic_file.hpp>

#include "../test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {
void write_file(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
}  // namespace

TEST_CASE("same_file: one file by device and inode, through symbolic and hard links", "[core][atomic_file]") {
  const std::string a = btfx_test::data_path("same_file_a"), b = btfx_test::data_path("same_file_b");
  const std::string sym = btfx_test::data_path("same_file_sym"), hard = btfx_test::data_path("same_file_hard");
  for (const auto& p : {a, b, sym, hard}) fs::remove(p);
  write_file(a, "a");
  write_file(b, "a");  // equal bytes, another file
  fs::create_symlink(a, sym);
  fs::create_hard_link(a, hard);
  CHECK(btfx::same_file(a, a));
  CHECK(btfx::same_file(a, sym));
  CHECK(btfx::same_file(hard, a));
  CHECK(btfx::same_file(sym, hard));
  CHECK_FALSE(btfx::same_file(a, b));
  CHECK_FALSE(btfx::same_file(a, btfx_test::data_path("same_file_missing")));

  CHECK_NOTHROW(btfx::require_not_an_input(b, {a}));
  CHECK_NOTHROW(btfx::require_not_an_input(btfx_test::data_path("same_file_missing"), {a, b}));
  for (const auto& out : {a, sym, hard}) {
    try {
      btfx::require_not_an_input(out, {b, a});
      FAIL("writing over an input was not refused: " << out);
    } catch (const btfx::error& e) {
      CHECK(e.code() == btfx::errc::invalid_argument);
      CHECK_THAT(e.what(), Catch::Contains("is the input '" + a + "'") && Catch::Contains("would destroy the input"));
    }
  }
}
