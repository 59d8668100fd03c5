# btfx-mpi import-images on 1, 2 and 3 ranks: the texel columns of an image folder split across ranks, the
# distributed randomized SVD, one FMF written by all; equal to btfx import-images to float rounding.
include(${CMAKE_CURRENT_LIST_DIR}/common_mpi.cmake)

# A measured image folder: renderings of a simulated leather under 3 lights x 3 views, with a sampling list.
btfx(simulate --material leather --size 40 --sample-size 16 --k 8 --out ${WORK}/sim)
render_image_folder(${WORK}/sim/reference.btf ${WORK}/images "0,0;45,90;60,180" "0,0;45,90;60,180")
file(WRITE ${WORK}/images/sampling.txt "${list}")
set(job ${WORK}/images --sampling ${WORK}/images/sampling.txt --k 5)
btfx(import-images ${job} --out ${WORK}/one.btf)
foreach(n 1 2 3)
  btfx_mpi(${n} import-images ${job} --out ${WORK}/mpi${n}.btf)
  if(NOT out MATCHES "imported 9 images .* with k = 5" OR NOT out MATCHES "on ${n} ranks")
    message(FATAL_ERROR "btfx-mpi import-images on ${n} ranks:\n${out}")
  endif()
  btfx(error ${WORK}/one.btf ${WORK}/mpi${n}.btf --no-perceptual)
  btfx_value(relative_error_percent e)
  if(e GREATER 0.001)
    message(FATAL_ERROR "btfx-mpi import-images on ${n} ranks differs from btfx by ${e} %")
  endif()
endforeach()
expect_mpi_failure(2 "--format: btfx-mpi import-images writes FMF" import-images ${job} --format dfmf
                   --out ${WORK}/bad.btf)
require_no_output(${WORK}/bad.btf*)

# The bytes of the distributed SVD, counted by the PMPI layer (benchmarks/mpi_traffic.cpp) on 2 ranks, against
# docs/scale-out.md's model: per sum of Y (1 + q = 3 of them) rank 1 sends its m × l doubles up the tree once
# (m = 27 rows, l = k + 10 = 15), plus the one-double sum of the writer's commit; per TSQR (3) it sends its
# l × l triangle and its height.
if(TRAFFIC)
  execute_process(COMMAND ${_mpirun} 2 -x LD_PRELOAD=${TRAFFIC} -x ASAN_OPTIONS=$ENV{ASAN_OPTIONS}:verify_asan_link_order=0
                          ${BTFX_MPI} import-images ${job} --out ${WORK}/traffic.btf
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${err}")
  math(EXPR y_bytes "3 * 27 * 15 * 8 + 8")
  math(EXPR triangle_bytes "3 * (15 * 15 * 8 + 8)")
  if(NOT rc EQUAL 0 OR NOT err MATCHES "rank 1: send/recv +[0-9]+ calls, sent +${y_bytes} B"
     OR NOT err MATCHES "rank 1: allgather +[0-9]+ calls, sent +([0-9]+) B")
    message(FATAL_ERROR "btfx-mpi import-images under the traffic counter: expected rank 1 to send ${y_bytes} B "
                        "point to point (the model)\n${out}\n${err}")
  endif()
  if(CMAKE_MATCH_1 LESS triangle_bytes)
    message(FATAL_ERROR "rank 1 gathered ${CMAKE_MATCH_1} B, below the model's ${triangle_bytes} B of triangles")
  endif()
endif()
