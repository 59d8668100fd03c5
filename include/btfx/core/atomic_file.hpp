#pragma once
/// \file
/// \brief `atomic_file`: write to a temporary beside the target and rename on success, so a failed run
/// never leaves a half-written output nor touches an existing file; `require_not_an_input`, so a job never
/// writes over one of its own inputs.
///
/// POSIX file descriptors underneath: sequential writes go through a small buffer, positioned writes
/// (`write_at`, `write_gather_at`) go straight to the kernel, so a writer that places rows at their file
/// offsets (io/progressive_btf.hpp) neither seeks a stream nor copies the rows into a buffer of its own.

#include <btfx/core/error.hpp>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

BTFX_BEGIN_NAMESPACE

/// \brief An output file that appears under its name only when `commit()` succeeds.
class atomic_file {
 public:
  explicit atomic_file(std::string path)
      : path_(std::move(path)),
        temp_(path_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(next_serial())) {
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0)
      detail::fail(errc::io, "cannot create '", temp_, "' (for '", path_, "'): ", std::strerror(errno),
                   "; check the folder exists and is writable");
  }
  atomic_file(const atomic_file&) = delete;
  atomic_file& operator=(const atomic_file&) = delete;
  ~atomic_file() {
    if (!committed_) {
      if (fd_ >= 0) ::close(fd_);
      std::remove(temp_.c_str());
    }
  }

  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return temp_; }

  /// Appends `n` bytes at the end of what was written sequentially.
  void write(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    if (buffer_.size() + n <= buffer_capacity) {
      buffer_.insert(buffer_.end(), p, p + n);
      return;
    }
    flush();
    if (n < buffer_capacity) buffer_.assign(p, p + n);
    else put_at(end_, p, n), end_ += n;
  }
  /// Writes `n` bytes at byte `at` (after what `write` buffered; the sequential end does not move).
  void write_at(std::uint64_t at, const void* data, std::size_t n) {
    flush();
    put_at(at, static_cast<const std::uint8_t*>(data), n);
  }
  /// Writes the pieces `parts[0 … count)` one after another from byte `at` (a gather: no copy in user memory).
  void write_gather_at(std::uint64_t at, const ::iovec* parts, std::size_t count) {
    flush();
    while (count > 0) {
      const int batch = int(count < std::size_t(IOV_MAX) ? count : std::size_t(IOV_MAX));
      std::uint64_t bytes = 0;
      for (int i = 0; i < batch; ++i) bytes += parts[i].iov_len;
      if (bytes == 0) {
        parts += batch, count -= std::size_t(batch);
        continue;
      }
      const ::ssize_t done = ::pwritev(fd_, parts, batch, ::off_t(at));
      if (done < 0 && errno == EINTR) continue;
      if (done <= 0) io_failure();
      if (std::uint64_t(done) < bytes) {  // a short write: finish the batch piece by piece
        std::uint64_t written = std::uint64_t(done);
        for (int i = 0; i < batch; ++i) {
          const std::uint64_t len = parts[i].iov_len, skip = written < len ? written : len;
          written -= skip;
          if (skip < len)
            put_at(at + skip, static_cast<const std::uint8_t*>(parts[i].iov_base) + skip, std::size_t(len - skip));
          at += len;
        }
      } else {
        at += bytes;
      }
      parts += batch;
      count -= std::size_t(batch);
    }
  }
  /// Writes what is buffered, closes and renames the temporary onto the target.
  void commit() {
    flush();
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) io_failure();
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
      detail::fail(errc::io, "cannot rename '", temp_, "' to '", path_, "': ", std::strerror(errno));
    committed_ = true;
  }

 private:
  static constexpr std::size_t buffer_capacity = std::size_t(1) << 18;
  /// Distinguishes temporaries of threads writing the same path in one process.
  static unsigned long next_serial() noexcept {
    static std::atomic<unsigned long> serial{0};
    return ++serial;
  }
  [[noreturn]] void io_failure() const {
    detail::fail(errc::io, "writing '", path_, "' failed: ", std::strerror(errno), " (disk full?)");
  }
  void put_at(std::uint64_t at, const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ::ssize_t done = ::pwrite(fd_, p, n, ::off_t(at));
      if (done < 0 && errno == EINTR) continue;
      if (done <= 0) io_failure();
      p += done, n -= std::size_t(done), at += std::uint64_t(done);
    }
  }
  void flush() {
    if (buffer_.empty()) return;
    put_at(end_, buffer_.data(), buffer_.size());
    end_ += buffer_.size();
    buffer_.clear();
  }

  std::string path_, temp_;
  int fd_ = -1;
  std::uint64_t end_ = 0;  ///< where the next sequential write goes
  std::vector<std::uint8_t> buffer_;
  bool committed_ = false;
};

/// \brief True when both paths name one existing file: the same device and inode, so a symbolic link (followed)
/// or a hard link to a file is that file. False when either does not exist.
inline bool same_file(const std::string& a, const std::string& b) noexcept {
  struct stat sa {
  }, sb{};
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
