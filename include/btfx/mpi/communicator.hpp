#pragma once
/// \file
/// \brief `mpi::environment` and `mpi::communicator`: the few MPI collectives a distributed btfx job needs, with
/// a fixed reduction order (results do not depend on the MPI library's choice of algorithm) and `agree`, which
/// turns one rank's failure into the same `btfx::error` on every rank (docs/scale-out.md).
///
/// Target `btfx::mpi` (CMake `find_package(MPI)`); the rest of btfx never includes this module.

#include <btfx/core/error.hpp>

#include <Eigen/Core>
// The C API only: the C++ bindings, removed in MPI-3, would also bring their own warnings.
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace mpi {

namespace detail {
/// MPI's text for the error code `rc` of a call whose error handler returns (MPI-IO).
inline std::string error_string(int rc) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  return std::string(text, std::size_t(len));
}
}  // namespace detail

/// \brief The error `communicator::agree` throws on every rank alike: a program may report it once (rank 0) and
/// end normally, where any other exception escaping a collective phase needs `MPI_Abort`.
class agreed_error : public btfx::error {
 public:
  using btfx::error::error;
};

/// \brief MPI_Init_thread (funneled: btfx's worker threads never call MPI) and MPI_Finalize. One per program.
class environment {
 public:
  environment(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  }
  environment(const environment&) = delete;
  environment& operator=(const environment&) = delete;
  ~environment() { MPI_Finalize(); }
};

/// \brief A communicator (MPI_COMM_WORLD by default) and the collectives of btfx's distributed jobs.
///
/// Every collective must be called by every rank in the same order, as in MPI. Sums use a fixed binary tree
/// (rank r adds rank r + 2^s at step s) and a broadcast of the root's result, so every rank holds the same bits
/// and a rerun with the same N gives the same bits.
class communicator {
 public:
  communicator() = default;
  explicit communicator(MPI_Comm c) : comm_(c) {}
  MPI_Comm get() const noexcept { return comm_; }
  int rank() const {
    int r = 0;
    MPI_Comm_rank(comm_, &r);
    return r;
  }
  int size() const {
    int n = 1;
    MPI_Comm_size(comm_, &n);
    return n;
  }
  void barrier() const { MPI_Barrier(comm_); }

  /// Element-wise sum over all ranks of `data[0 … n)`, in place, the same on every rank.
  void sum(double* data, std::size_t n) const {
    const int r = rank(), size_ = size();
    std::vector<double> other(n);
    for (int step = 1; step < size_; step *= 2) {
      if (r % (2 * step) == step) {
        send(data, n * sizeof(double), r - step);
        break;
      }
      if (r % (2 * step) == 0 && r + step < size_) {
        receive(other.data(), n * sizeof(double), r + step);
        for (std::size_t i = 0; i < n; ++i) data[i] += other[i];
      }
    }
    broadcast(data, n, 0);
  }
  /// `sum` of a double matrix or vector, in place.
  template <class Derived>
  void sum(Eigen::PlainObjectBase<Derived>& m) const {
    static_assert(std::is_same_v<typename Derived::Scalar, double>, "mpi::communicator::sum: double only");
    sum(m.data(), std::size_t(m.size()));
  }
  double sum(double v) const {
    sum(&v, 1);
    return v;
  }
  double max(double v) const {
    double out = v;
    MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return out;
  }
  /// `data[0 … n)` of rank `root` to every rank.
  template <class T>
  void broadcast(T* data, std::size_t n, int root) const {
    auto* p = reinterpret_cast<unsigned char*>(data);
    for (std::size_t done = 0, bytes = n * sizeof(T); done < bytes;) {
      const int chunk = int(std::min<std::size_t>(bytes - done, INT_MAX / 2));
      MPI_Bcast(p + done, chunk, MPI_BYTE, root, comm_);
      done += std::size_t(chunk);
    }
  }
  /// Rank `root`'s string on every rank.
  std::string broadcast(std::string s, int root) const {
    std::uint64_t n = s.size();
    broadcast(&n, 1, root);
    s.resize(std::size_t(n));
    broadcast(s.data(), s.size(), root);
    return s;
  }
  /// Every rank's `local` (any length), concatenated in rank order, on every rank: small things (sums, triangles,
  /// messages), below 2 GiB in all. \throws btfx::error errc::invalid_argument (on every rank) for more.
  template <class T>
  std::vector<T> all_gather(const std::vector<T>& local) const {
    const std::vector<int> counts = all_counts(local.size() * sizeof(T));
    std::vector<int> at(counts.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      if (total > std::size_t(INT_MAX)) break;
      at[i] = int(total), total += std::size_t(counts[i]);
    }
    if (total > std::size_t(INT_MAX))
      btfx::fail(errc::invalid_argument, "mpi: an all_gather of more than 2 GiB (MPI counts are int)");
    std::vector<T> out(total / sizeof(T));
    MPI_Allgatherv(local.data(), counts[std::size_t(rank())], MPI_BYTE, out.data(), counts.data(), at.data(), MPI_BYTE,
                   comm_);
    return out;
  }
  /// Every rank's `local` on rank `root` (concatenated in rank order; empty elsewhere), of any total size: the
  /// pieces go point to point, in chunks below MPI's int counts.
  template <class T>
  std::vector<T> gather(const std::vector<T>& local, int root) const {
    static_assert(std::is_trivially_copyable_v<T>, "mpi::communicator::gather: trivially copyable values");
    const std::vector<unsigned long long> sizes = all_gather(std::vector<unsigned long long>{local.size()});
    if (rank() != root) {
      send(local.data(), local.size() * sizeof(T), root);
      return {};
    }
    std::size_t total = 0;
    for (unsigned long long n : sizes) total += std::size_t(n);
    std::vector<T> out(total);
    std::size_t at = 0;
    for (std::size_t r = 0; r < sizes.size(); ++r) {
      if (int(r) == root) std::copy(local.begin(), local.end(), out.begin() + std::ptrdiff_t(at));
      else receive(out.data() + at, std::size_t(sizes[r]) * sizeof(T), int(r));
      at += std::size_t(sizes[r]);
    }
    return out;
  }

  /// \brief The outcome of a step on every rank: returns when no rank failed; otherwise throws, on every rank,
  /// the same `agreed_error` naming the first failed rank, its message and how many ranks failed. `failure` is
  /// this rank's exception (null when it succeeded). Collective.
  void agree(const std::exception_ptr& failure, const std::string& step) const {
    std::string mine;
    int code = -1;
    if (failure) {
      try {
        std::rethrow_exception(failure);
      } catch (const btfx::error& e) {
        mine = e.what(), code = int(e.code());
      } catch (const std::exception& e) {
        mine = e.what(), code = int(errc::io);
      } catch (...) {
        mine = "unknown exception", code = int(errc::io);
      }
    }
    int failed = failure ? 1 : 0, total = 0;
    MPI_Allreduce(&failed, &total, 1, MPI_INT, MPI_SUM, comm_);
    if (total == 0) return;
    std::vector<char> text(mine.begin(), mine.end());
    if (failure) text.push_back('\0');
    const std::vector<char> texts = all_gather(text);  // the ranks that succeeded add nothing
    const std::vector<int> codes = all_gather(std::vector<int>{code});
    const std::vector<int> flags = all_gather(std::vector<int>{failed});
    for (std::size_t r = 0; r < flags.size(); ++r) {
      if (flags[r] == 0) continue;
      const std::string who = total == int(flags.size()) && total > 1
                                  ? "every rank failed; rank " + std::to_string(r)
                                  : "rank " + std::to_string(r) + " of " + std::to_string(flags.size()) + " failed";
      throw agreed_error(
          errc(codes[r]),
          step + ": " + who + ": " + std::string(texts.data()) +
              (total > 1 && total < int(flags.size()) ? " (and " + std::to_string(total - 1) + " more)" : ""));
    }
  }
  /// Runs `f()` on every rank, then `agree` on its outcome (collective).
  template <class F>
  void step(const std::string& name, F&& f) const {
    std::exception_ptr failure;
    try {
      f();
    } catch (...) {
      failure = std::current_exception();
    }
    agree(failure, name);
  }

 private:
  /// `bytes` bytes from `p` to rank `to` (or into `p` from rank `from`), in chunks below MPI's int counts.
  void send(const void* p, std::size_t bytes, int to) const {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t done = 0; done < bytes;) {
      const int chunk = int(std::min<std::size_t>(bytes - done, INT_MAX / 2));
      MPI_Send(b + done, chunk, MPI_BYTE, to, 0, comm_);
      done += std::size_t(chunk);
    }
  }
  void receive(void* p, std::size_t bytes, int from) const {
    auto* b = static_cast<unsigned char*>(p);
    for (std::size_t done = 0; done < bytes;) {
      const int chunk = int(std::min<std::size_t>(bytes - done, INT_MAX / 2));
      MPI_Recv(b + done, chunk, MPI_BYTE, from, 0, comm_, MPI_STATUS_IGNORE);
      done += std::size_t(chunk);
    }
  }
  std::vector<int> all_counts(std::size_t bytes) const {
    if (bytes > std::size_t(INT_MAX)) btfx::fail(errc::invalid_argument, "mpi: a gather of ", bytes, " bytes");
    const int mine = int(bytes);
    std::vector<int> counts(static_cast<std::size_t>(size()));
    MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
    return counts;
  }

  MPI_Comm comm_ = MPI_COMM_WORLD;
};

}  // namespace mpi
BTFX_END_NAMESPACE
