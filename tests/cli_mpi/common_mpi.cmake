# Shared by the btfx-mpi test scripts (tests/cli_mpi/*.cmake, run by ctest as cli_mpi.<name>): the helpers of
# tests/cli/common.cmake for btfx, and btfx_mpi(N ARGS...) / expect_mpi_failure(N PATTERN ARGS...) for
# `mpirun -np N btfx-mpi ARGS...` (MPIRUN: mpirun and its flags up to the rank count flag).
include(${COMMON})
separate_arguments(_mpirun UNIX_COMMAND "${MPIRUN}")

# btfx_mpi(N ARGS...): runs btfx-mpi on N ranks, fails the test on a non-zero exit, leaves stdout in `out`.
function(btfx_mpi n)
  execute_process(COMMAND ${_mpirun} ${n} ${BTFX_MPI} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np ${n} btfx-mpi ${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  message(STATUS "mpirun -np ${n} btfx-mpi ${ARGN}\n${out}")
endfunction()

# expect_mpi_failure(N PATTERN ARGS...): btfx-mpi on N ranks must fail, its stderr matching PATTERN; `err` left.
function(expect_mpi_failure n pattern)
  execute_process(COMMAND ${_mpirun} ${n} ${BTFX_MPI} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np ${n} btfx-mpi ${ARGN}: expected a failure\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "mpirun -np ${n} btfx-mpi ${ARGN}: stderr does not match '${pattern}':\n${err}")
  endif()
  set(err "${err}" PARENT_SCOPE)
  message(STATUS "failed as expected (${rc}): ${err}")
endfunction()

# require_no_output(GLOB...): a failed job left nothing under these names (nor a temporary beside them).
function(require_no_output)
  file(GLOB left ${ARGN})
  if(left)
    message(FATAL_ERROR "a failed job left files behind: ${left}")
  endif()
endfunction()
