#pragma once
/// \file
/// \brief `atomic_file`: write to a temporary beside the target and rename on success, so a failed run
/// never leaves a half-written output nor touches an existing file.

#include <btfx/core/error.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

BTFX_BEGIN_NAMESPACE

/// \brief An output file that appears under its name only when `commit()` succeeds.
class atomic_file {
 public:
  explicit atomic_file(std::string path)
      : path_(std::move(path)), temp_(path_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(next_serial())) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) detail::fail(errc::io, "cannot create '", temp_, "' (for '", path_, "'): check the folder exists and is writable");
  }
  atomic_file(const atomic_file&) = delete;
  atomic_file& operator=(const atomic_file&) = delete;
  ~atomic_file() {
    if (!committed_) {
      out_.close();
      std::remove(temp_.c_str());
    }
  }

  std::ofstream& stream() noexcept { return out_; }
  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return temp_; }

  void write(const void* data, std::size_t n) {
    out_.write(static_cast<const char*>(data), std::streamsize(n));
    if (!out_) detail::fail(errc::io, "writing '", path_, "' failed (disk full?)");
  }
  /// Flushes, closes and renames the temporary onto the target.
  void commit() {
    out_.flush();
    out_.close();
    if (!out_) detail::fail(errc::io, "writing '", path_, "' failed (disk full?)");
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
      detail::fail(errc::io, "cannot rename '", temp_, "' to '", path_, "'");
    committed_ = true;
  }

 private:
  /// Distinguishes temporaries of threads writing the same path in one process.
  static unsigned long next_serial() noexcept {
    static std::atomic<unsigned long> serial{0};
    return ++serial;
  }
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

BTFX_END_NAMESPACE
