# The btfx command-line program and the teaching examples.
file(GLOB BTFX_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/btfx/*.cpp)  # a command is a file
if(NOT TARGET btfx::sane)
  list(FILTER BTFX_CLI_SOURCES EXCLUDE REGEX "/sane_device\\.cpp$")  # the SANE opener needs libsane
endif()
# prepare_scans and extrapolate_to_file instantiated once (<btfx/pipeline/instances.hpp>) for every program below
# that calls them; linking this target defines BTFX_EXTERN_PIPELINE, so the others only declare them.
add_library(btfx_pipeline_instances STATIC pipeline_instances.cpp)
target_compile_definitions(btfx_pipeline_instances PUBLIC BTFX_EXTERN_PIPELINE)
target_link_libraries(btfx_pipeline_instances PUBLIC btfx::image_io btfx_native PRIVATE btfx_warnings)
# The jobs' option parsing and steps, and the pictures, are shared with btfx-mpi: compiled once for both.
set(BTFX_CLI_SHARED btfx/extrapolate_job.cpp btfx/import_job.cpp btfx/convert_job.cpp btfx/common.cpp btfx/pictures.cpp)
list(TRANSFORM BTFX_CLI_SHARED PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM BTFX_CLI_SOURCES ${BTFX_CLI_SHARED})
add_library(btfx_cli_shared OBJECT ${BTFX_CLI_SHARED})
btfx_unity(btfx_cli_shared)
target_link_libraries(btfx_cli_shared PUBLIC btfx::image_io btfx_warnings btfx_native btfx_pipeline_instances)
add_executable(btfx_cli ${BTFX_CLI_SOURCES})
target_link_libraries(btfx_cli PRIVATE btfx_cli_shared)
set_target_properties(btfx_cli PROPERTIES OUTPUT_NAME btfx)
btfx_unity(btfx_cli 32)  # one batch: its commands share instantiations (121 s; 88 + 81 + 25 s in three of 8, GCC 12)
# btfx view's page (examples/btfx/viewer/index.html) is compiled in as a string: the program needs no data files.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/btfx/viewer/index.html BTFX_VIEWER_HTML)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/btfx/viewer/viewer_html.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/btfx_generated/viewer_html.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/btfx/viewer/index.html)
target_include_directories(btfx_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/btfx_generated)
target_link_libraries(btfx_cli PRIVATE btfx::image_io btfx_warnings btfx_native)
if(TARGET btfx::sane)
  target_link_libraries(btfx_cli PRIVATE btfx::sane)
endif()

# btfx-mpi: btfx's extrapolate, import-images and convert on the ranks of an MPI job, with the same arguments (the option
# parsing and the job's steps are the btfx program's own files).
if(TARGET btfx::mpi)
  add_executable(btfx_mpi_cli btfx-mpi/main.cpp)
  set_target_properties(btfx_mpi_cli PROPERTIES OUTPUT_NAME btfx-mpi)
  target_link_libraries(btfx_mpi_cli PRIVATE btfx_cli_shared btfx::mpi btfx::image_io btfx_warnings btfx_native)
endif()

# The teaching examples (docs/examples.md): one program each, our warnings, smoke-run by tests/CMakeLists.txt.
set(BTFX_EXAMPLES extrapolate_minimal extrapolate_pipeline custom_scan_device custom_feature custom_search renderer_integration renderer_plugins simulate_scene)
foreach(_example ${BTFX_EXAMPLES})
  add_executable(example_${_example} ${_example}/main.cpp)
  target_link_libraries(example_${_example} PRIVATE btfx::btfx btfx_warnings btfx_native)
endforeach()
# Only these read or write image files.
target_link_libraries(example_extrapolate_minimal PRIVATE btfx::image_io)
# The CLI's flags, so its output can be compared byte for byte with `btfx extrapolate`'s.
target_link_libraries(example_extrapolate_pipeline PRIVATE btfx::image_io btfx_native btfx_pipeline_instances)
target_link_libraries(example_renderer_integration PRIVATE btfx::image_io)
