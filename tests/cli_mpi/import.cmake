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
