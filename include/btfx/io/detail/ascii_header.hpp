#pragma once
/// \file
/// \brief `ascii_header`: the whitespace-separated text header of PNM and PFM files, read field by field
/// with the byte offset of each problem in the error message.

#include <btfx/core/error.hpp>

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// \brief Reads the text fields of a PNM/PFM header from a file's bytes, starting after its magic number.
class ascii_header {
 public:
  /// \param comments whether `#` starts a comment running to the end of the line (PNM, not PFM).
  ascii_header(const std::vector<unsigned char>& bytes, const std::string& path, const char* format, std::size_t start,
               bool comments)
      : bytes_(bytes), path_(path), format_(format), pos_(start), comments_(comments) {
    if (pos_ < bytes_.size() && !is_space(bytes_[pos_]) && !(comments_ && bytes_[pos_] == '#'))
      fail_at(pos_, "magic number", " must be followed by whitespace (not a ", format_, " file?)");
  }

  /// Offset of the next unread byte (the raster's start once `end()` has been read).
  std::size_t offset() const noexcept { return pos_; }

  /// The next token (ended by whitespace or, with comments, '#'); `field` names it in errors.
  std::string_view token(const char* field) {
    skip_separators(field);
    const std::size_t begin = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_]) && !(comments_ && bytes_[pos_] == '#')) ++pos_;
    // A header always ends in whitespace and a raster, so a field that runs into the end of the file is cut off.
    if (pos_ == bytes_.size()) fail_at(begin, field, " is cut off by the end of the file (truncated?)");
    return {reinterpret_cast<const char*>(bytes_.data()) + begin, pos_ - begin};
  }

  /// A decimal unsigned integer field.
  std::uint64_t unsigned_field(const char* field) {
    const std::size_t at = pos_;
    const std::string_view t = token(field);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range) fail_at(at, field, " '", t, "' is too large (corrupt file?)");
    if (ec != std::errc() || end != t.data() + t.size()) fail_at(at, field, " '", t, "' is not an unsigned integer");
    return v;
  }

  /// A real-number field (locale-independent; an optional leading '+' is accepted).
  double real_field(const char* field) {
    const std::size_t at = pos_;
    std::string_view t = token(field);
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size()) fail_at(at, field, " '", t, "' is not a number");
    return v;
  }

  /// The single whitespace byte that separates the last field from the binary raster.
  void end(const char* after) {
    if (pos_ >= bytes_.size() || !is_space(bytes_[pos_]))
      fail_at(pos_, "expected", " one whitespace byte after the ", after, " and before the raster",
              pos_ >= bytes_.size() ? ", found the end of the file (truncated?)" : "");
    ++pos_;
  }

 private:
  static bool is_space(unsigned char c) noexcept {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  void skip_separators(const char* field) {
    while (pos_ < bytes_.size()) {
      if (is_space(bytes_[pos_])) ++pos_;
      else if (comments_ && bytes_[pos_] == '#')
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      else return;
    }
    fail_at(pos_, field, " is missing: the header ends at the end of the file (truncated?)");
  }
  template <class... Parts>
  [[noreturn]] void fail_at(std::size_t at, const char* field, Parts&&... parts) const {
    fail(errc::format, "'", path_, "': ", format_, " header, byte ", at, ": ", field, std::forward<Parts>(parts)...);
  }

  const std::vector<unsigned char>& bytes_;
  const std::string& path_;
  const char* format_;
  std::size_t pos_;
  bool comments_;
};

}  // namespace detail
BTFX_END_NAMESPACE
