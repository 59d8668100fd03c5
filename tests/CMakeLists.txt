find_package(Catch2 REQUIRED)
include(Catch)

# tests/<module>/<component>.cpp mirror include/btfx/<module>/<component>.hpp.
file(GLOB BTFX_CORE_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/btf/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/features/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/extrap/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/device/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/hard_cases/*.cpp)

# For quick development builds: -DBTFX_TEST_FILTER=<regex> compiles only the matching test files.
set(BTFX_TEST_FILTER "" CACHE STRING "regex: build only the test sources that match (development)")
if(BTFX_TEST_FILTER)
  list(FILTER BTFX_CORE_TESTS INCLUDE REGEX "${BTFX_TEST_FILTER}")
endif()

# Catch2's implementation (catch_session.cpp) is compiled once for every test program and kept out of unity
# batches: it must be the first to include catch.hpp in its TU. btfx_test_main is the plain main (object files
# are linked only into the targets that name their library, so each program names both).
add_library(btfx_catch_session OBJECT catch_session.cpp)
target_link_libraries(btfx_catch_session PRIVATE Catch2::Catch2 btfx_warnings)
add_library(btfx_test_main OBJECT test_main.cpp)
target_link_libraries(btfx_test_main PRIVATE btfx_warnings)
target_compile_definitions(btfx_catch_session PRIVATE BTFX_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
target_compile_definitions(btfx_test_main PRIVATE BTFX_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
add_executable(btfx_tests ${BTFX_CORE_TESTS})
target_link_libraries(btfx_tests PRIVATE btfx_test_main btfx_catch_session btfx::image_io Catch2::Catch2 btfx_warnings)
# The test files share most instantiations, so fewer, larger batches cost less in all (GCC 12, -O3, AMD EPYC): two
# batches of 32 and 25 files compile in 172 + 165 s, four of 16, 16, 16, 9 took 115 + 175 + 108 + 96 s. One batch
# would not compile (two files define the same helpers) and would end the build on one core.
btfx_unity(btfx_tests 32)
target_compile_definitions(btfx_tests PRIVATE BTFX_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data)
# Every test has a time limit, so a hang fails with the test's name instead of running into CI's limit
# (the slowest unit test takes ~40 s under ASan; the sane.* entries set their own, below).
catch_discover_tests(btfx_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data PROPERTIES TIMEOUT 600)

# SANE: only with btfx::sane. One executable of its own, run under with_sane_stack.sh, which gives it a private
# SANE_CONFIG_DIR and a saned on 127.0.0.1 (in a private network namespace when possible) that it stops by PID.
if(TARGET btfx::sane)
  file(GLOB BTFX_SANE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/device/sane/*.cpp)
  add_executable(btfx_sane_tests ${BTFX_SANE_TESTS})
  target_link_libraries(btfx_sane_tests PRIVATE btfx_test_main btfx_catch_session btfx::sane Catch2::Catch2 btfx_warnings)
  btfx_unity(btfx_sane_tests)
  target_compile_definitions(btfx_sane_tests PRIVATE BTFX_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
  # One ctest entry per test file, each with its own stack, so they run in parallel.
  foreach(_tag frame options scan errors)
    add_test(NAME sane.${_tag}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/device/sane/with_sane_stack.sh $<TARGET_FILE:btfx_sane_tests> "[${_tag}]")
  endforeach()
  add_test(NAME sane.other
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/device/sane/with_sane_stack.sh $<TARGET_FILE:btfx_sane_tests>
                   "[sane]~[frame]~[options]~[scan]~[errors]")
  # A hung backend must not hang CI; ctest's kill takes the wrapper's saned with it.
  # They talk to a real saned with read delays and timeouts: run them alone, not beside the parallel suite
  # (sane.errors failed once on a machine loaded by two builds).
  set_tests_properties(sane.frame sane.options sane.scan sane.errors sane.other PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # with_sane_stack.sh restarts a run that hangs in libsane's test backend: after 25 s under the sanitizers (a
  # run takes up to ~7 s there with clang's ASan: sane.scan 6.3 s), 20 s otherwise (~6 s). They run serially, so
  # a hang idles the other core for that long.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    set(_btfx_sane_hang 25)
  else()
    set(_btfx_sane_hang 20)
  endif()
  set_tests_properties(sane.frame sane.options sane.scan sane.errors sane.other
                       PROPERTIES ENVIRONMENT BTFX_SANE_HANG_SECONDS=${_btfx_sane_hang})
  # Without a private network namespace the saned instances would share port 6566.
  execute_process(COMMAND unshare --net true RESULT_VARIABLE _btfx_no_netns OUTPUT_QUIET ERROR_QUIET)
  if(NOT _btfx_no_netns EQUAL 0)
    set_tests_properties(sane.frame sane.options sane.scan sane.errors sane.other PROPERTIES RESOURCE_LOCK saned_port)
  endif()
endif()

# The command-line program, end to end: tests/cli/<name>.cmake is the ctest cli.<name>
# (common.cmake is their shared helper; scan.cmake needs the SANE backend).
if(TARGET btfx_cli)
  file(GLOB _btfx_cli_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
  foreach(_script IN LISTS _btfx_cli_scripts)
    get_filename_component(_name ${_script} NAME_WE)
    if(_name STREQUAL "common" OR (_name STREQUAL "scan" AND NOT TARGET btfx::sane))
      continue()
    endif()
    add_test(NAME cli.${_name}
             COMMAND ${CMAKE_COMMAND} -DBTFX=$<TARGET_FILE:btfx_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_${_name}
                     -P ${_script})
  endforeach()
  # cli.view needs a browser; without one it says so and counts as skipped, not passed.
  set_tests_properties(cli.view PROPERTIES SKIP_REGULAR_EXPRESSION "BTFX_SKIPPED")
endif()

# MPI (btfx::mpi): the collectives, the distributed SVD and the collective writer on 1 … 4 ranks (tests/mpi, one
# program that every rank runs), and btfx-mpi end to end against btfx (tests/cli_mpi/*.cmake, ctest cli_mpi.*).
# Loopback only: OpenMPI's shared-memory and self transports.
if(TARGET btfx::mpi)
  set(BTFX_MPIRUN ${MPIEXEC_EXECUTABLE})
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _btfx_mpi_version ERROR_QUIET)
  if(_btfx_mpi_version MATCHES "Open MPI|OpenRTE")
    # HWLOC_COMPONENTS=-pci: with more ranks than cores every rank discovers the PCI devices itself, and under
    # AddressSanitizer libpciaccess's parse of pci.ids made `mpirun -np 3` take 12.4 s (1.1 s without the scan).
    list(APPEND BTFX_MPIRUN --oversubscribe --allow-run-as-root --mca btl self,vader --mca btl_vader_single_copy_mechanism none
         -x HWLOC_COMPONENTS=-pci)
  endif()
  file(GLOB BTFX_MPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  add_executable(btfx_mpi_tests ${BTFX_MPI_TESTS})
  target_link_libraries(btfx_mpi_tests PRIVATE btfx_catch_session btfx::mpi Catch2::Catch2 btfx_warnings)
  btfx_unity(btfx_mpi_tests)
  target_compile_definitions(btfx_mpi_tests PRIVATE BTFX_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
  foreach(_n 1 2 3 4)
    add_test(NAME mpi.ranks_${_n} COMMAND ${BTFX_MPIRUN} ${MPIEXEC_NUMPROC_FLAG} ${_n} $<TARGET_FILE:btfx_mpi_tests>
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data)
    set_tests_properties(mpi.ranks_${_n} PROPERTIES TIMEOUT 300 PROCESSORS 2)
  endforeach()
  if(TARGET btfx_mpi_cli AND TARGET btfx_cli)
    file(GLOB _btfx_cli_mpi_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi/*.cmake)
    set(_btfx_traffic "")  # the PMPI byte counter of benchmarks/mpi_traffic.cpp, when the benchmarks are built
    if(BTFX_BUILD_BENCHMARKS AND BTFX_HAVE_IMAGE_IO)
      set(_btfx_traffic -DTRAFFIC=$<TARGET_FILE:btfx_mpi_traffic>)
    endif()
    foreach(_script IN LISTS _btfx_cli_mpi_scripts)
      get_filename_component(_name ${_script} NAME_WE)
      if(_name STREQUAL "common_mpi")
        continue()
      endif()
      string(REPLACE ";" " " _mpirun "${BTFX_MPIRUN};${MPIEXEC_NUMPROC_FLAG}")
      add_test(NAME cli_mpi.${_name}
               COMMAND ${CMAKE_COMMAND} -DBTFX=$<TARGET_FILE:btfx_cli> -DBTFX_MPI=$<TARGET_FILE:btfx_mpi_cli>
                       ${_btfx_traffic}
                       "-DMPIRUN=${_mpirun}" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_mpi_${_name}
                       -DCOMMON=${CMAKE_CURRENT_SOURCE_DIR}/cli/common.cmake -P ${_script})
      set_tests_properties(cli_mpi.${_name} PROPERTIES TIMEOUT 600 PROCESSORS 2)
    endforeach()
  endif()
endif()

# A consumer project built against the *installed* tree with find_package(btfx).
add_test(NAME consumer.find_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

# The module graph of include/btfx (docs/architecture.md#module-graph): a forbidden include or a cycle fails.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME layering.module_graph
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layering ${PROJECT_SOURCE_DIR})
endif()

# Concept checks give the documented static_assert message (compile-fail cases in tests/compile_fail/).
get_target_property(_btfx_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_btfx_nanoflann_inc nanoflann::nanoflann INTERFACE_INCLUDE_DIRECTORIES)
set(_btfx_cf_flags "-I${PROJECT_SOURCE_DIR}/include")
foreach(dir ${_btfx_eigen_inc} ${_btfx_nanoflann_inc})
  string(APPEND _btfx_cf_flags " -I${dir}")
endforeach()
add_test(NAME compile_fail.concept_messages
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DFLAGS=${_btfx_cf_flags}"
                 -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/run.cmake)

# Examples, smoke-run: each teaching example (examples/, docs/examples.md) runs on small data and checks its output.
if(TARGET btfx_cli AND TARGET example_extrapolate_minimal)
  # these run on `btfx simulate` output (extrapolate_pipeline: the same bytes as `btfx extrapolate`)
  foreach(_example extrapolate_minimal extrapolate_pipeline renderer_integration renderer_plugins)
    add_test(NAME example.${_example}
             COMMAND ${CMAKE_COMMAND} -DBTFX=$<TARGET_FILE:btfx_cli> -DEXAMPLE=$<TARGET_FILE:example_${_example}>
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_${_example}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/${_example}.cmake)
  endforeach()
  foreach(_example custom_scan_device custom_feature custom_search simulate_scene)  # these check themselves
    add_test(NAME example.${_example} COMMAND example_${_example})
  endforeach()
endif()

# The same limit for the script-driven entries (cli.*, consumer.*, compile_fail.*, example.*): the slowest,
# consumer.find_package, builds a program against the installed tree in ~100 s.
get_property(_btfx_tests DIRECTORY PROPERTY TESTS)
foreach(_test IN LISTS _btfx_tests)
  get_test_property(${_test} TIMEOUT _btfx_timeout)
  if(NOT _btfx_timeout)
    set_tests_properties(${_test} PROPERTIES TIMEOUT 900)
  endif()
endforeach()

# The slowest entries start first (ctest runs the highest COST first, and a fresh build has no timings yet), so
# the parallel suite does not end on one long test while the other core idles.
foreach(_test consumer.find_package cli_mpi.extrapolate cli_mpi.convert cli.compare cli.calibrate cli.view
              cli.formats compile_fail.concept_messages example.renderer_plugins)
  if(TEST ${_test})
    set_tests_properties(${_test} PROPERTIES COST 60)
  endif()
endforeach()

# Under AddressSanitizer (.ci/variants) leak checks are off for these, address and UB checks stay on:
# libsane's dlopen'ed backends (test, net) leak their buffers and are unloaded by sane_exit, and OpenMPI keeps
# its own allocations past MPI_Finalize, so LeakSanitizer reports them as "<unknown module>" or in libmpi.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  foreach(_test IN LISTS _btfx_tests)
    if(_test MATCHES "^(sane\\.|cli\\.scan$|mpi\\.|cli_mpi\\.)")
      set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
    endif()
  endforeach()
endif()
