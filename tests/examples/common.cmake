# Helpers of the example smoke tests: run a command and fail the test with its output if it fails.
function(example_run out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# Simulates a small leather sample into ${dir}: sample.btf, reference.btf, scan_{000,090,180,270}.png.
function(example_simulate btfx dir)
  file(REMOVE_RECURSE ${dir})
  example_run(_out ${btfx} simulate --size 48 --sample-size 16 --k 6 --out ${dir})
endfunction()
