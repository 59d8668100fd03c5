find_package(Catch2 REQUIRED)
include(Catch)

# tests/<module>/<component>.cpp mirror include/btfx/<module>/<component>.hpp.
file(GLOB BTFX_CORE_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/btf/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/features/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/extrap/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/device/*.cpp)

# For quick development builds: -DBTFX_TEST_FILTER=<regex> compiles only the matching test files.
set(BTFX_TEST_FILTER "" CACHE STRING "regex: build only the test sources that match (development)")
if(BTFX_TEST_FILTER)
  list(FILTER BTFX_CORE_TESTS INCLUDE REGEX "${BTFX_TEST_FILTER}")
endif()

add_executable(btfx_tests test_main.cpp ${BTFX_CORE_TESTS})
target_link_libraries(btfx_tests PRIVATE btfx::image_io Catch2::Catch2 btfx_warnings)
target_compile_definitions(btfx_tests PRIVATE BTFX_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data)
catch_discover_tests(btfx_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data)

# The command-line program, end to end.
if(TARGET btfx_cli)
  add_test(NAME cli.round_trip
           COMMAND ${CMAKE_COMMAND} -DBTFX=$<TARGET_FILE:btfx_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_round_trip
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/round_trip.cmake)
  add_test(NAME cli.errors
           COMMAND ${CMAKE_COMMAND} -DBTFX=$<TARGET_FILE:btfx_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_errors
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/errors.cmake)
endif()

# A consumer project built against the *installed* tree with find_package(btfx).
add_test(NAME consumer.find_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
