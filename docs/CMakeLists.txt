# API documentation: `cmake --build build --target docs` writes build/docs/html/index.html.
# Only when Doxygen is installed (Debian package doxygen); the snippets come from the compiled examples.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(BTFX_DOXYGEN_OUTPUT ${CMAKE_CURRENT_BINARY_DIR})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Doxygen: API documentation in ${CMAKE_CURRENT_BINARY_DIR}/html"
    VERBATIM)
else()
  message(STATUS "btfx: Doxygen not found, no `docs` target (apt-get install doxygen)")
endif()
