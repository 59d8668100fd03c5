#pragma once
/// \file
/// \brief `parallel_for`: static, deterministic partitioning of an index range over std::threads.

#include <btfx/core/config.hpp>

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Number of worker threads to use when the caller says 0 (= all hardware threads).
inline unsigned resolve_threads(unsigned requested) noexcept {
  if (requested > 0) return requested;
  unsigned h = std::thread::hardware_concurrency();
  return h ? h : 1u;
}

/// \brief Calls `body(begin, end)` on disjoint chunks of [0, n) from `threads` threads.
/// Each index is handled exactly once by a body that must not depend on the chunking, so
/// results are the same for any thread count. The first exception is rethrown in the caller.
template <class Body>
void parallel_for(index_t n, unsigned threads, Body&& body) {
  threads = std::max(1u, std::min<unsigned>(resolve_threads(threads), static_cast<unsigned>(std::max<index_t>(n, 1))));
  if (threads == 1 || n < 2) {
    if (n > 0) body(index_t(0), n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  const index_t chunk = (n + threads - 1) / threads;
  for (unsigned t = 0; t < threads; ++t) {
    const index_t b = std::min<index_t>(n, chunk * t), e = std::min<index_t>(n, b + chunk);
    pool.emplace_back([&, t, b, e] {
      try {
        if (b < e) body(b, e);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

BTFX_END_NAMESPACE
