# Catch2 v2 benchmarks. Debian's Catch2WithMain was built without benchmarking, so the benchmarks have
# their own main and every file sees CATCH_CONFIG_ENABLE_BENCHMARKING.
find_package(Catch2 REQUIRED)

# BTFX_BENCHMARKS_CHECK_ONLY (the clang variant of .ci/variants, which runs no benchmark): the benchmark programs
# become OBJECT libraries compiled with -fsyntax-only. clang's diagnostics all come from its front end, so -Werror
# checks the same as in a full compile, at a fraction of its time; the README build compiles and links them whole.
function(btfx_benchmark_program name)
  if(BTFX_BENCHMARKS_CHECK_ONLY)
    add_library(${name} OBJECT ${ARGN})
    target_compile_options(${name} PRIVATE -fsyntax-only)
  else()
    add_executable(${name} ${ARGN})
  endif()
endfunction()

btfx_benchmark_program(btfx_benchmarks main.cpp median_listener.cpp compression.cpp eval.cpp extrapolation.cpp registration.cpp search.cpp simulation.cpp)
target_compile_definitions(btfx_benchmarks PRIVATE CATCH_CONFIG_ENABLE_BENCHMARKING)
set_source_files_properties(main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)  # Catch2's implementation
btfx_unity(btfx_benchmarks)
target_link_libraries(btfx_benchmarks PRIVATE btfx::image_io Catch2::Catch2 btfx_warnings btfx_native)

# The paper's scale: four A4 scans at 1200 dpi, made once by "[.a4_fixture]", then "[.a4]" (a4.cpp; its own
# program, so the fixture's generator is not part of the other benchmarks' run).
btfx_benchmark_program(btfx_a4 main.cpp median_listener.cpp a4.cpp)
target_compile_definitions(btfx_a4 PRIVATE CATCH_CONFIG_ENABLE_BENCHMARKING)
target_link_libraries(btfx_a4 PRIVATE btfx::image_io Catch2::Catch2 btfx_warnings btfx_native)

# Table 2 of the paper on the simulated materials: one program, Markdown + PNG into a directory (table2.cpp).
btfx_benchmark_program(btfx_table2 table2.cpp)
target_link_libraries(btfx_table2 PRIVATE btfx::image_io btfx_warnings btfx_native)

# Distributed compression on the ranks of an MPI job (mpi.cpp; docs/scale-out.md): its own main, inside MPI.
if(TARGET btfx::mpi)
  btfx_benchmark_program(btfx_mpi_benchmarks mpi.cpp median_listener.cpp)
  target_compile_definitions(btfx_mpi_benchmarks PRIVATE CATCH_CONFIG_ENABLE_BENCHMARKING)
  target_link_libraries(btfx_mpi_benchmarks PRIVATE btfx::mpi Catch2::Catch2 btfx_warnings btfx_native)
  # The bytes each rank hands to MPI, counted by a PMPI layer loaded with LD_PRELOAD (mpi_traffic.cpp).
  add_library(btfx_mpi_traffic MODULE mpi_traffic.cpp)
  target_link_libraries(btfx_mpi_traffic PRIVATE MPI::MPI_CXX btfx_warnings)
endif()
