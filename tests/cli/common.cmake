# Shared by the CLI test scripts: run btfx (the program in BTFX) and require success, or expect a clean
# failure with a one-line message. Standard input comes from BTFX_STDIN when the caller sets it.
# Including it starts the script from an empty ${WORK}.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# scan_files(VAR DIR): the four scans btfx simulate or btfx scan-set write into DIR (0, 90, 180, 270 degrees).
function(scan_files var dir)
  set(${var} ${dir}/scan_000.png ${dir}/scan_090.png ${dir}/scan_180.png ${dir}/scan_270.png PARENT_SCOPE)
endfunction()
macro(_btfx_stdin)
  set(input)
  if(DEFINED BTFX_STDIN)
    set(input INPUT_FILE ${BTFX_STDIN})
  endif()
endmacro()

# btfx(ARGS...): runs btfx, fails the test on a non-zero exit, leaves stdout in `out`.
function(btfx)
  _btfx_stdin()
  execute_process(COMMAND ${BTFX} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err ${input})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "btfx ${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  message(STATUS "btfx ${ARGN}\n${out}")
endfunction()

# expect_failure(PATTERN ARGS...): btfx must exit non-zero with one stderr line matching PATTERN.
function(expect_failure pattern)
  _btfx_stdin()
  execute_process(COMMAND ${BTFX} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err ${input})
  if(rc EQUAL 0 OR NOT rc MATCHES "^[0-9]+$")
    message(FATAL_ERROR "btfx ${ARGN}: expected a clean failure, got '${rc}'\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "btfx ${ARGN}: stderr does not match '${pattern}':\n${err}")
  endif()
  string(REGEX MATCHALL "\n" lines "${err}")
  list(LENGTH lines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "btfx ${ARGN}: expected exactly one line on stderr:\n${err}")
  endif()
  message(STATUS "ok (${rc}): ${err}")
endfunction()

# The number on the "NAME: X" line of the last btfx() output (${out}) into VAR.
function(btfx_value name var)
  string(REGEX MATCH "${name}: ([-0-9.eE+]+)" m "${out}")
  if(NOT m)
    message(FATAL_ERROR "no '${name}:' line in:\n${out}")
  endif()
  set(${var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

# render_image_folder(BTF DIR VIEWS LIGHTS): `btfx render` of BTF for every view × light ("THETA,PHI" lists) into
# DIR/l<light>_v<view>.png (an image folder as a measurement device writes it); its sampling list in `list`.
function(render_image_folder btf dir views lights)
  file(MAKE_DIRECTORY ${dir})
  set(lines "")
  foreach(v IN LISTS views)
    foreach(l IN LISTS lights)
      string(REPLACE "," "_" name "l${l}_v${v}")
      btfx(render ${btf} --light ${l} --view ${v} --out ${dir}/${name}.png)
      string(REPLACE "," " " la "${l}")
      string(REPLACE "," " " va "${v}")
      string(APPEND lines "${la} ${va} ${name}.png\n")
    endforeach()
  endforeach()
  set(list "${lines}" PARENT_SCOPE)
endfunction()
