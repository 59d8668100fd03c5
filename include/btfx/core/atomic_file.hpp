#pragma once
/// \file
/// \brief `atomic_file`: write to a temporary beside the target and rename on success, so a failed run
/// never leaves a half-written output nor touches an existing file; `require_not_an_input`, so a job never
/// writes over one of its own inputs.

#include <btfx/core/error.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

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

/// \brief True when both paths name one existing file: the same device and inode, so a symbolic link (followed)
/// or a hard link to a file is that file. False when either does not exist.
inline bool same_file(const std::string& a, const std::string& b) noexcept {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/// \brief Refuses to write `output` when it is one of `inputs` (`same_file`): the rename at `commit()` would
/// replace the input with the result. A missing output is fine.
/// \throws btfx::error errc::invalid_argument naming both paths
inline void require_not_an_input(const std::string& output, const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs)
    if (same_file(output, in))
      detail::fail(errc::invalid_argument, "the output '", output, "' is the input '", in,
                   "' (the same file): writing it would destroy the input; choose another output path");
}

BTFX_END_NAMESPACE
