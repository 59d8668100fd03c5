# btfx-mpi convert on 1, 2 and 3 ranks against btfx convert, on a material from a photograph (gimp-data's burlap
# as albedo and relief): each rank reads only its share of the input's eigen-texture rows. Truncations and the
# exact DFMF -> FMF write btfx's bytes; the re-compressions and FMF -> DFMF equal btfx's file to rounding.
include(${CMAKE_CURRENT_LIST_DIR}/common_mpi.cmake)

set(photo /usr/share/gimp/2.0/patterns/Fabric/burlap.pat)
if(EXISTS ${photo})
  btfx(simulate --material photo --photo ${photo} --photo-scale 0.75 --size 40 --sample-size 16 --k 8 --out ${WORK}/sim)
else()  # gimp-data is installed by scripts/install-deps; without it, the built-in leather
  btfx(simulate --material leather --size 40 --sample-size 16 --k 8 --out ${WORK}/sim)
endif()
set(fmf ${WORK}/sim/reference.btf)
btfx(convert ${fmf} ${WORK}/ylog.btf --format dfmf --colour ylog_u_over_y)
set(ylog ${WORK}/ylog.btf)

# NAME IN OPTIONS... : btfx convert and btfx-mpi convert on 1, 2, 3 ranks; `same` 1 = identical bytes.
function(convert_case name same in)
  btfx(convert ${in} ${WORK}/${name}.one.btf ${ARGN})
  file(SHA256 ${WORK}/${name}.one.btf one)
  foreach(n 1 2 3)
    btfx_mpi(${n} convert ${in} ${WORK}/${name}.mpi${n}.btf ${ARGN})
    if(NOT out MATCHES "converted .* on ${n} ranks")
      message(FATAL_ERROR "btfx-mpi convert ${name} on ${n} ranks:\n${out}")
    endif()
    file(SHA256 ${WORK}/${name}.mpi${n}.btf many)
    if(same AND NOT many STREQUAL one)
      message(FATAL_ERROR "btfx-mpi convert ${name} on ${n} ranks: not btfx convert's bytes")
    endif()
    btfx(error ${WORK}/${name}.one.btf ${WORK}/${name}.mpi${n}.btf --no-perceptual)
    btfx_value(relative_error_percent e)
    if(e GREATER 0.001)
      message(FATAL_ERROR "btfx-mpi convert ${name} on ${n} ranks differs from btfx by ${e} %")
    endif()
  endforeach()
endfunction()

btfx(convert ${fmf} ${WORK}/rgb.btf --format dfmf)
set(rgb ${WORK}/rgb.btf)

convert_case(k4_f16 1 ${fmf} --k 4 --precision f16)  # truncation
convert_case(dfmf_k3 1 ${ylog} --k 3)                # per-channel truncation
convert_case(rgb_to_fmf 1 ${rgb} --format fmf)       # exact, the channels side by side
convert_case(to_rgb 0 ${fmf} --format dfmf)          # exact, a TSQR of VΣ across the ranks
convert_case(to_ylog 0 ${fmf} --format dfmf --colour ylog_u_over_y --precision f64)  # re-compression per channel
convert_case(ylog_to_fmf 0 ${ylog} --format fmf --k 6)                             # re-compression

# The output is never one of the inputs; a missing input is named; nothing is left behind.
file(SHA256 ${fmf} before)
expect_mpi_failure(2 "every rank failed.*is the input" convert ${fmf} ${fmf} --k 2)
file(SHA256 ${fmf} after)
if(NOT after STREQUAL before)
  message(FATAL_ERROR "btfx-mpi convert onto its input changed it")
endif()
expect_mpi_failure(2 "missing.btf" convert ${WORK}/missing.btf ${WORK}/bad.btf)
require_no_output(${WORK}/bad.btf*)
