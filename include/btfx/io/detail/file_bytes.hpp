#pragma once
/// \file
/// \brief The whole of a file in memory, so decoders check every size a header claims against what is there.

#include <btfx/core/error.hpp>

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

}  // namespace detail
BTFX_END_NAMESPACE
