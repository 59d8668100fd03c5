#pragma once
/// \file
/// \brief One sane_init / sane_exit per process, reference-counted, and the mutex that serialises SANE calls.
#ifndef BTFX_SANE_SCANNER_INCLUDED
#error "include <btfx/device/sane_scanner.hpp>, not its detail headers"
#endif

#include <btfx/device/detail/sane_status.hpp>

#include <mutex>

#include <pthread.h>
#include <signal.h>
#include <time.h>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// The SANE API is not thread-safe (SANE.md pitfall 11): every call goes through this mutex.
inline std::mutex& sane_mutex() {
  static std::mutex m;
  return m;
}
/// \brief Holds the SANE mutex for one call and keeps SIGPIPE from killing the process meanwhile: the net backend
/// writes to sockets saned may have closed (after an error or a cancel). SIGPIPE is blocked in this thread and a
/// pending one raised by the call is consumed, so the process's signal handling is left as it was.
class sane_lock {
 public:
  sane_lock() : lock_(sane_mutex()) {
    sigset_t pipe;
    sigemptyset(&pipe);
    sigaddset(&pipe, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe, &old_);
  }
  ~sane_lock() {
    sigset_t pending;
    sigpending(&pending);
    if (!was_pending_ && sigismember(&pending, SIGPIPE) == 1) {
      sigset_t pipe;
      sigemptyset(&pipe);
      sigaddset(&pipe, SIGPIPE);
      const timespec now{0, 0};
      sigtimedwait(&pipe, nullptr, &now);
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  sane_lock(const sane_lock&) = delete;
  sane_lock& operator=(const sane_lock&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  sigset_t old_{};
  bool was_pending_ = false;
};

/// How many `sane_library` handles are alive; guarded by `sane_mutex()`.
inline int& sane_references() {
  static int n = 0;
  return n;
}

/// \brief A reference to the initialised SANE library: the first one calls sane_init, the last one sane_exit
/// (SANE.md pitfall 12). Copying takes another reference.
class sane_library {
 public:
  sane_library() {
    sane_lock lock;
    if (sane_references() == 0) {
      SANE_Int version = 0;
      // The first init reads SANE_CONFIG_DIR and loads the backends named in dll.conf.
      if (const SANE_Status s = sane_init(&version, nullptr); s != SANE_STATUS_GOOD)
        sane_fail(s, "(library)", "sane_init");
    }
    ++sane_references();
  }
  sane_library(const sane_library&) : sane_library() {}
  sane_library& operator=(const sane_library&) noexcept { return *this; }
  ~sane_library() {
    sane_lock lock;
    if (--sane_references() == 0) sane_exit();
  }
  /// Live references (for tests).
  static int references() {
    sane_lock lock;
    return sane_references();
  }
};

}  // namespace detail
BTFX_END_NAMESPACE
