# The btfx command-line program and the teaching examples.
add_executable(btfx_cli btfx/main.cpp btfx/common.cpp btfx/simulate.cpp btfx/extrapolate.cpp btfx/inspect.cpp btfx/demo.cpp)
set_target_properties(btfx_cli PROPERTIES OUTPUT_NAME btfx)
target_link_libraries(btfx_cli PRIVATE btfx::image_io btfx_warnings btfx_native)
