#pragma once
/// \file
/// \brief Assembles the frames SANE delivers (GRAY, RGB, or RED/GREEN/BLUE passes; known or unknown length)
/// into one interleaved image of sample codes.
#ifndef BTFX_SANE_SCANNER_INCLUDED
#error "include <btfx/device/sane_scanner.hpp>, not its detail headers"
#endif

#include <btfx/core/config.hpp>
#include <btfx/core/error.hpp>

#include <sane/sane.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief A scan as the device delivered it: sample codes in [0, 2^depth − 1], row-major, channels interleaved
/// (1 = gray, 3 = RGB), line padding removed. 1-bit gray is stored as SANE sends it (1 = black).
struct sane_scan {
  index_t width = 0, height = 0;
  int channels = 0, depth = 0;
  std::vector<std::uint16_t> samples;  ///< width × height × channels
  std::uint16_t at(index_t x, index_t y, int c) const { return samples[size_t((y * width + x) * channels + c)]; }
};

namespace detail {

/// \brief Collects the bytes of each frame line by line, using bytes_per_line as the stride (SANE.md pitfall 6),
/// 16-bit samples in host order (pitfall 1), and growing when the line count is unknown (pitfall 8).
class sane_frame_assembler {
 public:
  explicit sane_frame_assembler(std::string device) : device_(std::move(device)) {}

  /// Starts a frame with the parameters sane_get_parameters gave after its sane_start (pitfall 5).
  void begin_frame(const SANE_Parameters& p) {
    const bool colour_pass = p.format == SANE_FRAME_RED || p.format == SANE_FRAME_GREEN || p.format == SANE_FRAME_BLUE;
    if (p.format != SANE_FRAME_GRAY && p.format != SANE_FRAME_RGB && !colour_pass)
      bad("frame format ", int(p.format), " is not GRAY, RGB, RED, GREEN or BLUE");
    if (p.depth != 1 && p.depth != 8 && p.depth != 16) bad("depth ", p.depth, " is not 1, 8 or 16 bits");
    frame_samples_ = p.format == SANE_FRAME_RGB ? 3 : 1;
    const int channels = p.format == SANE_FRAME_GRAY ? 1 : 3;
    if (p.pixels_per_line <= 0) bad("a frame of ", p.pixels_per_line, " pixels per line");
    const long long payload = (static_cast<long long>(p.pixels_per_line) * frame_samples_ * p.depth + 7) / 8;
    if (p.bytes_per_line < payload)
      bad(p.bytes_per_line, " bytes per line cannot hold ", p.pixels_per_line, " pixels of ", frame_samples_, "x",
          p.depth, " bits");
    if (p.lines == 0 || p.lines < -1) bad("a frame of ", p.lines, " lines");
    if (frames_ == 0) {
      scan_.width = p.pixels_per_line;
      scan_.channels = channels;
      scan_.depth = p.depth;
    } else if (scan_.width != p.pixels_per_line || scan_.channels != channels || scan_.depth != p.depth ||
               !colour_pass || frame_samples_ != 1) {
      bad("frame ", frames_ + 1, " (", p.pixels_per_line, " pixels, ", channels, " channels, ", p.depth,
          " bits) does not continue frame 1 (", scan_.width, ", ", scan_.channels, ", ", scan_.depth, ")");
    }
    channel_ = p.format == SANE_FRAME_GREEN ? 1 : p.format == SANE_FRAME_BLUE ? 2 : 0;
    if (colour_pass) {
      if (seen_[channel_]) bad("two ", channel_ == 0 ? "RED" : channel_ == 1 ? "GREEN" : "BLUE", " frames");
      seen_[channel_] = true;
    }
    params_ = p;
    line_.assign(size_t(p.bytes_per_line), 0);
    filled_ = 0;
    row_ = 0;
    ++frames_;
  }

  /// Bytes as sane_read returned them; a line is decoded as soon as it is complete.
  void feed(const unsigned char* data, size_t n) {
    while (n > 0) {
      const size_t take = std::min(n, line_.size() - filled_);
      std::memcpy(line_.data() + filled_, data, take);
      filled_ += take;
      data += take;
      n -= take;
      if (filled_ == line_.size()) decode_line();
    }
  }

  /// The frame reached EOF: it must hold whole lines, exactly `lines` of them when that was known (pitfall 9).
  void end_frame() {
    const long long got = static_cast<long long>(row_) * params_.bytes_per_line + static_cast<long long>(filled_);
    if (params_.lines > 0 && (row_ != params_.lines || filled_ != 0))
      bad("the frame ended after ", got, " of ", static_cast<long long>(params_.lines) * params_.bytes_per_line,
          " bytes (", row_, " of ", params_.lines,
          " lines): the scan is incomplete; check the connection and scan again");
    if (filled_ != 0)
      bad("the frame ended inside line ", row_ + 1, " (", filled_, " of ", params_.bytes_per_line,
          " bytes): the scan is incomplete; scan again");
    if (row_ == 0) bad("the frame ended before its first line");
    if (frames_ == 1) {
      scan_.height = row_;
    } else if (row_ != scan_.height) {
      bad("frame ", frames_, " has ", row_, " lines but frame 1 had ", scan_.height);
    }
    last_ = params_.last_frame != SANE_FALSE;
  }

  /// True once the frame marked last_frame has ended.
  bool complete() const noexcept { return last_; }
  int frames() const noexcept { return frames_; }

  /// The assembled scan; three-pass scans need all three colours (pitfall 7).
  sane_scan take() {
    if (!last_) bad("the scan has no last frame");
    if (frame_samples_ == 1 && scan_.channels == 3 && !(seen_[0] && seen_[1] && seen_[2]))
      bad("the three-pass scan ended without its", seen_[0] ? "" : " RED", seen_[1] ? "" : " GREEN",
          seen_[2] ? "" : " BLUE", " frame (through saned, sane-backends 1.2 loses the first pass: scan locally)");
    scan_.samples.resize(size_t(scan_.width * scan_.height * scan_.channels));
    return std::move(scan_);
  }

 private:
  template <class... Parts>
  [[noreturn]] void bad(Parts&&... parts) const {
    fail(errc::device, "SANE device '", device_, "': ", std::forward<Parts>(parts)...);
  }

  void decode_line() {
    if (params_.lines > 0 && row_ >= params_.lines)
      bad("the device sent more than the ", params_.lines, " lines it announced");
    const size_t row_samples = size_t(scan_.width) * size_t(scan_.channels);
    const size_t need = (size_t(row_) + 1) * row_samples;
    if (scan_.samples.size() < need) {
      // Known length: allocate once; unknown: grow geometrically.
      const size_t rows = params_.lines > 0 ? size_t(params_.lines) : std::max<size_t>(64, 2 * size_t(row_));
      scan_.samples.resize(std::max(need, rows * row_samples));
    }
    std::uint16_t* out = scan_.samples.data() + size_t(row_) * row_samples;
    const size_t samples = size_t(scan_.width) * size_t(frame_samples_);
    const int stride = frame_samples_ == 3 ? 1 : scan_.channels;  // RGB lines fill all channels, passes one
    std::uint16_t* dst = out + channel_;
    const unsigned char* src = line_.data();
    for (size_t s = 0; s < samples; ++s) {
      std::uint16_t v;
      if (params_.depth == 16) {
        std::memcpy(&v, src + 2 * s, 2);  // host byte order, as SANE sends 16-bit samples
      } else if (params_.depth == 8) {
        v = src[s];
      } else {
        v = std::uint16_t((src[s / 8] >> (7 - s % 8)) & 1u);  // most significant bit first
      }
      dst[s * size_t(stride)] = v;
    }
    ++row_;
    filled_ = 0;
  }

  std::string device_;
  sane_scan scan_;
  SANE_Parameters params_{};
  std::vector<unsigned char> line_;
  size_t filled_ = 0;
  SANE_Int row_ = 0;
  int frames_ = 0, frame_samples_ = 1, channel_ = 0;
  bool seen_[3] = {false, false, false};
  bool last_ = false;
};

}  // namespace detail
BTFX_END_NAMESPACE
