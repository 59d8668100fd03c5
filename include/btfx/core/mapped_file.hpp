#pragma once
/// \file
/// \brief `mapped_file`: a whole file's bytes, read-only, memory-mapped where the system can, else read.
///
/// The Bonn readers decode only the components they are asked for, so a mapping touches only those pages of
/// a multi-gigabyte file. Mapping is POSIX `mmap` (`MAP_PRIVATE`, `PROT_READ`) when `<sys/mman.h>` exists.
/// The fallback, on a system without it, when the mapping fails (a file system that cannot map, an exhausted
/// address space), or when asked for with `file_access::read`, reads the whole file into memory: the same
/// bytes, at the cost of reading all of them once. Either way the file is not locked: a file changed while it
/// is viewed is the caller's concern (a mapping may show the change, a read copy does not).

#include <btfx/core/error.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>
#if defined(__has_include)
#if __has_include(<sys/mman.h>) && __has_include(<fcntl.h>) && __has_include(<unistd.h>)
#define BTFX_HAS_MMAP 1
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>
#endif
#endif

BTFX_BEGIN_NAMESPACE

/// How `mapped_file` gets the bytes.
enum class file_access {
  map,  ///< memory-map them, reading them instead when the system cannot map this file
  read  ///< read them into memory
};

/// \brief The bytes of a regular file, read-only, for the object's lifetime (movable, not copyable).
/// \throws btfx::error errc::io when the file cannot be opened, is not a regular file, or cannot be read
class mapped_file {
 public:
  template <class = void>
  explicit mapped_file(const std::string& path, file_access access = file_access::map) {
#ifdef BTFX_HAS_MMAP
    // One descriptor for the check, the mapping and the read, so what is checked is what is viewed. O_NONBLOCK:
    // opening a FIFO does not wait for a writer (it is refused below); regular files ignore the flag.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) fail_to_open(path, errno);
    const struct closer {
      int fd;
      ~closer() { ::close(fd); }
    } close_fd{fd};
    struct ::stat st {};
    if (::fstat(fd, &st) != 0) fail_to_open(path, errno);
    if (!S_ISREG(st.st_mode)) fail(errc::io, "'", path, "' is not a regular file");
    if (access == file_access::map && map(fd, std::size_t(st.st_size))) return;
    read(fd, path);
#else
    struct ::stat st {};
    if (::stat(path.c_str(), &st) != 0) fail_to_open(path, errno);
    if (!S_ISREG(st.st_mode)) fail(errc::io, "'", path, "' is not a regular file");
    read(path);
#endif
  }
  mapped_file(mapped_file&& o) noexcept { swap(o); }
  mapped_file& operator=(mapped_file&& o) noexcept {
    mapped_file tmp(std::move(o));
    swap(tmp);
    return *this;
  }
  mapped_file(const mapped_file&) = delete;
  mapped_file& operator=(const mapped_file&) = delete;
  ~mapped_file() {
#ifdef BTFX_HAS_MMAP
    if (mapped_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
#endif
  }

  const std::uint8_t* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  /// True when the bytes are a mapping of the file, false when they were read (or the file is empty).
  bool mapped() const noexcept { return mapped_; }

 private:
  void swap(mapped_file& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(mapped_, o.mapped_);
    buffer_.swap(o.buffer_);  // a vector's swap keeps its elements where they are, so data_ stays valid
  }

  template <class = void>
  [[noreturn]] static void fail_to_open(const std::string& path, int e) {
    fail(errc::io, "cannot open '", path, "' for reading: ", std::strerror(e));
  }
  void keep(std::vector<std::uint8_t> bytes) noexcept {
    buffer_ = std::move(bytes);
    data_ = buffer_.empty() ? nullptr : buffer_.data();
    size_ = buffer_.size();
  }

#ifdef BTFX_HAS_MMAP
  /// Maps the `n` bytes of the open regular file `fd`; false (nothing held) when the system cannot map it, so the
  /// caller reads it instead.
  bool map(int fd, std::size_t n) noexcept {
    if (n == 0) return true;  // mmap of 0 bytes fails; an empty file is an empty view
    void* p = ::mmap(nullptr, n, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) return false;
    data_ = static_cast<const std::uint8_t*>(p);
    size_ = n;
    mapped_ = true;
    return true;
  }
  template <class = void>
  void read(int fd, const std::string& path) {
    std::vector<std::uint8_t> bytes;
    std::uint8_t chunk[65536];
    for (;;) {
      const ::ssize_t got = ::read(fd, chunk, sizeof chunk);
      if (got == 0) break;
      if (got < 0) {
        if (errno == EINTR) continue;
        const int e = errno;
        fail(errc::io, "cannot read '", path, "': ", std::strerror(e));
      }
      bytes.insert(bytes.end(), chunk, chunk + got);
    }
    keep(std::move(bytes));
  }
#else
  template <class = void>
  void read(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) fail_to_open(path, errno);
    std::vector<std::uint8_t> bytes;
    std::uint8_t chunk[65536];
    for (std::size_t got; (got = std::fread(chunk, 1, sizeof chunk, f)) > 0;)
      bytes.insert(bytes.end(), chunk, chunk + got);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) fail(errc::io, "cannot read '", path, "'");
    keep(std::move(bytes));
  }
#endif

  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::vector<std::uint8_t> buffer_;  ///< the read bytes, when not mapped
};

BTFX_END_NAMESPACE
