#pragma once
/// \file
/// \brief `btfx::error`: what went wrong, where, and what to do.

#include <btfx/core/config.hpp>

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// Error categories; the message carries the details.
enum class errc {
  invalid_argument,  ///< a parameter is out of range or inconsistent
  invalid_input,     ///< input data (image, matrix, constraint vector) is unusable, e.g. not finite
  io,                ///< a file could not be opened, read or written
  format,            ///< a file is not in the expected format (field and byte offset in the message)
  device,            ///< a scan device failed
  numerical          ///< a numerical routine did not converge or lost all precision
};

inline const char* to_string(errc c) noexcept {
  switch (c) {
    case errc::invalid_argument: return "invalid argument";
    case errc::invalid_input: return "invalid input";
    case errc::io: return "I/O error";
    case errc::format: return "format error";
    case errc::device: return "device error";
    case errc::numerical: return "numerical error";
  }
  return "error";
}

/// The one exception type btfx throws for bad input, I/O and device failures.
class error : public std::runtime_error {
 public:
  error(errc code, const std::string& what) : std::runtime_error(what), code_(code) {}
  errc code() const noexcept { return code_; }

 private:
  errc code_;
};

/// \brief Throws `btfx::error(code, message)`, the message the `parts` streamed one after another: the error
/// helper for the library and for programs built on it (`btfx::fail(errc::invalid_argument, "--k must be ≥ 1, got ",
/// k)`).
template <class... Args>
[[noreturn]] void fail(errc code, Args&&... parts) {
  std::ostringstream s;
  (s << ... << std::forward<Args>(parts));
  throw error(code, s.str());
}

namespace detail {
using btfx::fail;  // the library's headers say detail::fail; the same function
}  // namespace detail

/// Outcome of a numerical routine that does not throw (Eigen's `ComputationInfo` idea).
enum class computation_info { success, no_convergence, numerical_issue };

BTFX_END_NAMESPACE
