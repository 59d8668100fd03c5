#pragma once
/// \file
/// \brief Version, namespace macros and the index type shared by every btfx header.

#include <cstddef>
#include <cstdint>

#define BTFX_VERSION_MAJOR 0
#define BTFX_VERSION_MINOR 1
#define BTFX_VERSION_PATCH 0

// `inline namespace v0` keeps two btfx versions in one program from mixing (ODR).
// One line each, as they read at the top and bottom of every header.
// clang-format off
#define BTFX_BEGIN_NAMESPACE namespace btfx { inline namespace v0 {
#define BTFX_END_NAMESPACE } }
// clang-format on

// Keeps a small hot kernel out of line: it is generated once per translation unit instead of inside every
// instantiation that calls it (compile time), at the cost of one call per use.
#if defined(_MSC_VER)
#define BTFX_NOINLINE __declspec(noinline)
#else
#define BTFX_NOINLINE __attribute__((noinline))
#endif

BTFX_BEGIN_NAMESPACE
/// Signed index for texels, rows and components (Eigen's convention).
using index_t = std::ptrdiff_t;
BTFX_END_NAMESPACE
