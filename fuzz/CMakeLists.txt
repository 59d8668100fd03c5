# libFuzzer targets for btfx's readers (docs/fuzzing.md). A project of its own, configured separately with clang:
#   CXX=clang++ cmake -S fuzz -B build-fuzz && cmake --build build-fuzz -j2
# It does not touch the main build. fuzz/run builds every target and runs each for a bounded time.
cmake_minimum_required(VERSION 3.16)
project(btfx_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "btfx fuzz targets need clang (libFuzzer): configure with CXX=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(PNG REQUIRED)

set(BTFX_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
set(_san -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# One target per reader: fuzz_<name> from targets/<name>.cpp, its seeds in corpus/<name>/.
# Debian's libstb.so (the JPEG and PNG decoders) is not instrumented: its own bugs show only as crashes.
foreach(_name fmf dfmf image jpeg json)
  add_executable(fuzz_${_name} targets/${_name}.cpp)
  target_include_directories(fuzz_${_name} PRIVATE ${BTFX_INCLUDE})
  target_link_libraries(fuzz_${_name} PRIVATE Eigen3::Eigen nanoflann::nanoflann PkgConfig::STB PNG::PNG)
  target_compile_definitions(fuzz_${_name} PRIVATE BTFX_HAS_IMAGE_IO=1)
  target_compile_options(fuzz_${_name} PRIVATE ${_san} -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
  target_link_options(fuzz_${_name} PRIVATE ${_san})
endforeach()

# Writes the seed corpus with btfx's own writers (run once; the result is committed under corpus/).
add_executable(make_corpus make_corpus.cpp)
target_include_directories(make_corpus PRIVATE ${BTFX_INCLUDE})
target_link_libraries(make_corpus PRIVATE Eigen3::Eigen nanoflann::nanoflann PkgConfig::STB PNG::PNG)
target_compile_definitions(make_corpus PRIVATE BTFX_HAS_IMAGE_IO=1)
