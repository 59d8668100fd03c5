cmake_minimum_required(VERSION 3.16)
project(btfx_consumer LANGUAGES CXX)
find_package(btfx 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE btfx::btfx)

# One of the bundled examples, built from its source exactly as a user who copies it would: only
# find_package(btfx) and btfx::btfx (docs/examples.md).
set(BTFX_EXAMPLE_SOURCE "" CACHE FILEPATH "examples/custom_search/main.cpp of the btfx source tree")
if(BTFX_EXAMPLE_SOURCE)
  add_executable(consumer_example ${BTFX_EXAMPLE_SOURCE})
  target_link_libraries(consumer_example PRIVATE btfx::btfx)
endif()
