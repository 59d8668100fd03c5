cmake_minimum_required(VERSION 3.16)
project(btfx VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Extrapolating large-scale material BTFs from a small sample and four flatbed scans")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(BTFX_TOP_LEVEL ON)
else()
  set(BTFX_TOP_LEVEL OFF)
endif()
option(BTFX_BUILD_TESTS "Build the test suite" ${BTFX_TOP_LEVEL})
option(BTFX_BUILD_EXAMPLES "Build the examples and the btfx program" ${BTFX_TOP_LEVEL})
option(BTFX_BUILD_BENCHMARKS "Build the Catch2 benchmarks" ${BTFX_TOP_LEVEL})
# The btfx program, the examples and the benchmarks are the user's own programs: by default they use the CPU they
# are built on (AVX2/AVX-512 kernels in the search and GEMM; docs/performance.md#whole-jobs).
# The library's targets never carry the flag. OFF builds a program that runs on any x86-64.
option(BTFX_NATIVE "Build the btfx program, examples and benchmarks for the local CPU (-march=native)" ON)
option(BTFX_WERROR "Treat warnings in btfx's own targets as errors (CI)" OFF)
option(BTFX_HEADER_CHECK "Target btfx_header_check: every public header compiled alone in its own TU (CI)" OFF)
# CI's clang variant runs no benchmark: there they are only compile-checked (benchmarks/CMakeLists.txt).
option(BTFX_BENCHMARKS_CHECK_ONLY "Compile-check the benchmark programs with -fsyntax-only, build none (CI, clang)" OFF)
# Our tests, the btfx program and the benchmarks compile in batches of sources (CMake unity build): most of a
# TU's time is instantiating the same library templates, so batching halves the build. Turn it off for quick
# edit-compile cycles on one file. It never affects the library targets a consumer links.
option(BTFX_UNITY_BUILD "Build btfx's own multi-file programs as unity batches" ON)

if(BTFX_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED) # Debian's 1.4.3 reports 1.4.2: ask for no version
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# --- btfx::btfx: the header-only core (Eigen + nanoflann + std::thread) ---
add_library(btfx INTERFACE)
add_library(btfx::btfx ALIAS btfx)
target_include_directories(btfx INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(btfx INTERFACE cxx_std_17)
target_link_libraries(btfx INTERFACE Eigen3::Eigen nanoflann::nanoflann Threads::Threads)

# btfx_optional_target(NAME FOUND MESSAGE LINK...): when FOUND, the INTERFACE target btfx_NAME (btfx::NAME) on top
# of btfx, linking LINK and defining BTFX_HAS_<NAME>=1, and BTFX_HAVE_<NAME> ON; otherwise MESSAGE and OFF.
function(btfx_optional_target name found message)
  string(TOUPPER ${name} _up)
  if(NOT ${found})
    message(STATUS "btfx: ${message}")
    set(BTFX_HAVE_${_up} OFF PARENT_SCOPE)
    return()
  endif()
  add_library(btfx_${name} INTERFACE)
  add_library(btfx::${name} ALIAS btfx_${name})
  set_target_properties(btfx_${name} PROPERTIES EXPORT_NAME ${name})
  target_link_libraries(btfx_${name} INTERFACE btfx ${ARGN})
  target_compile_definitions(btfx_${name} INTERFACE BTFX_HAS_${_up}=1)
  set(BTFX_HAVE_${_up} ON PARENT_SCOPE)
endfunction()

# --- btfx::image_io: PNG (stb reads 8/16-bit, libpng writes 16-bit), PNM, PFM ---
pkg_check_modules(STB IMPORTED_TARGET stb)
find_package(PNG)
set(_btfx_image_io_found OFF)
if(STB_FOUND AND PNG_FOUND)
  set(_btfx_image_io_found ON)
endif()
btfx_optional_target(image_io _btfx_image_io_found "stb or libpng not found, btfx::image_io (and the examples) disabled"
                     PkgConfig::STB PNG::PNG)

# --- btfx::sane: sane_scanner, a ScanDevice over libsane (Debian libsane-dev, pkg-config sane-backends) ---
pkg_check_modules(SANE IMPORTED_TARGET sane-backends)
btfx_optional_target(sane SANE_FOUND "libsane (sane-backends) not found, btfx::sane and its tests disabled"
                     PkgConfig::SANE)

# --- btfx::mpi: distributed compression and extrapolation over MPI (Debian libopenmpi-dev; docs/scale-out.md) ---
# The C API from C++ (the deprecated C++ bindings are not used).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
btfx_optional_target(mpi MPI_CXX_FOUND "no MPI found, btfx::mpi, btfx-mpi and their tests disabled" MPI::MPI_CXX)

# Warnings for our own targets only; never put on the INTERFACE targets.
add_library(btfx_warnings INTERFACE)
target_compile_options(btfx_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion -Wshadow>)
if(BTFX_WERROR)
  # GCC 12 reports a false -Wrestrict inside libstdc++'s std::string in C++20 mode (GCC bug 105651).
  target_compile_options(btfx_warnings INTERFACE -Werror $<$<CXX_COMPILER_ID:GNU>:-Wno-error=restrict>)
endif()
# Usage: btfx_unity(target): a unity batch of sources, where the batch size keeps both cores busy.
# btfx_unity(target [batch]): batches of 8 sources by default.
function(btfx_unity target)
  set(batch 8)
  if(ARGC GREATER 1)
    set(batch ${ARGV1})
  endif()
  if(BTFX_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
endfunction()
add_library(btfx_native INTERFACE)
if(BTFX_NATIVE)
  # GCC 12's AVX-512 intrinsics headers trip -Wmaybe-uninitialized and -Wuninitialized on their own
  # _mm512_undefined values under -march=native; the portable -Werror build of .ci/variants keeps both on.
  target_compile_options(btfx_native INTERFACE -march=native
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized>)
endif()

# --- install + export ---
install(DIRECTORY include/btfx DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_btfx_targets btfx)
if(BTFX_HAVE_IMAGE_IO)
  list(APPEND _btfx_targets btfx_image_io)
endif()
if(BTFX_HAVE_SANE)
  list(APPEND _btfx_targets btfx_sane)
endif()
if(BTFX_HAVE_MPI)
  list(APPEND _btfx_targets btfx_mpi)
endif()
install(TARGETS ${_btfx_targets} EXPORT btfxTargets)
install(EXPORT btfxTargets NAMESPACE btfx:: DESTINATION ${CMAKE_INSTALL_DATADIR}/btfx/cmake)
set(BTFX_CONFIG_HAS_IMAGE_IO ${BTFX_HAVE_IMAGE_IO})
set(BTFX_CONFIG_HAS_SANE ${BTFX_HAVE_SANE})
set(BTFX_CONFIG_HAS_MPI ${BTFX_HAVE_MPI})
configure_package_config_file(cmake/btfxConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/btfxConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/btfx/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/btfxConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/btfxConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/btfxConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/btfx/cmake)

if(BTFX_HEADER_CHECK)
  include(cmake/header_check.cmake)
endif()
# scripts/check-layering as a target too (it is also the ctest layering.module_graph).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_custom_target(check_layering COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layering
                    ${PROJECT_SOURCE_DIR} VERBATIM)
endif()
if(BTFX_BUILD_EXAMPLES AND BTFX_HAVE_IMAGE_IO)
  add_subdirectory(examples)
endif()
if(BTFX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BTFX_BUILD_BENCHMARKS AND BTFX_HAVE_IMAGE_IO)
  add_subdirectory(benchmarks)
endif()
if(BTFX_TOP_LEVEL)
  add_subdirectory(docs)  # the `docs` target (Doxygen), only when doxygen is installed
endif()
