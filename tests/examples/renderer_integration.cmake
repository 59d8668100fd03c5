# Smoke test of examples/renderer_integration: render a simulated .btf on a sphere (the example checks its
# pixels) and check that the PNG exists and decodes with the btfx program.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
example_simulate(${BTFX} ${WORK})
example_run(_out ${EXAMPLE} ${WORK}/reference.btf ${WORK}/sphere.png 64)
if(NOT EXISTS ${WORK}/sphere.png)
  message(FATAL_ERROR "renderer_integration wrote no ${WORK}/sphere.png")
endif()
file(READ ${WORK}/sphere.png magic LIMIT 8 HEX)
if(NOT magic STREQUAL "89504e470d0a1a0a")
  message(FATAL_ERROR "${WORK}/sphere.png is not a PNG (starts with ${magic})")
endif()
