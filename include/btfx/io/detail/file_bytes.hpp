#pragma once
/// \file
/// \brief The whole of a file in memory, so decoders check every size a header claims against what is there.

#include <btfx/core/error.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// \brief The bytes of `path`; throws `errc::io` naming the file when it cannot be opened or read.
inline std::vector<unsigned char> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(errc::io, "cannot open '", path, "': ", std::strerror(errno));
  // Only a regular file has a size to trust: seeking to the end of a folder reports an absurd one.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::is_regular_file(status)) fail(errc::io, "cannot read '", path, "': not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(errc::io, "cannot read '", path, "': ", ec.message());
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    fail(errc::io, "cannot read '", path, "': it ended early or failed (", std::strerror(errno), ")");
  return bytes;
}

/// The first bytes of a file and its whole size: enough to parse a header and check it against the file.
struct file_head {
  std::vector<unsigned char> bytes;
  std::size_t size = 0;
};

/// \brief Opens `path` as `f` and reads its first `max_bytes` bytes (fewer for a shorter file); `f` stays open for
/// the rows a header locates. Throws `errc::io` naming the file when it cannot be opened or read.
inline file_head read_file_head(std::ifstream& f, const std::string& path, std::size_t max_bytes) {
  f.open(path, std::ios::binary);
  if (!f) fail(errc::io, "cannot open '", path, "': ", std::strerror(errno));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::status(path, ec)) || ec)
    fail(errc::io, "cannot read '", path, "': not a regular file");
  file_head h;
  h.size = static_cast<std::size_t>(std::filesystem::file_size(path, ec));
  if (ec) fail(errc::io, "cannot read '", path, "': ", ec.message());
  h.bytes.resize(std::min(h.size, max_bytes));
  if (!f.read(reinterpret_cast<char*>(h.bytes.data()), std::streamsize(h.bytes.size())))
    fail(errc::io, "cannot read '", path, "': it ended early or failed (", std::strerror(errno), ")");
  return h;
}

/// \brief Reads `n` bytes at `offset` of the open file `f` into `out`; `what` says which (e.g. "rows 3 to 9").
inline void read_file_range(std::ifstream& f, const std::string& path, std::size_t offset, unsigned char* out,
                            std::size_t n, const std::string& what) {
  f.seekg(std::streamoff(offset));
  if (!f.read(reinterpret_cast<char*>(out), std::streamsize(n)))
    fail(errc::io, "cannot read ", what, " of '", path, "'");
}

}  // namespace detail
BTFX_END_NAMESPACE
