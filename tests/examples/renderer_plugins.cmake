# examples/renderer_plugins checks its Mitsuba-3-style and pbrt-v4-style plugins itself (weight = eval / pdf,
# the units, the horizon, importance against uniform sampling): on the simulated leather, on a DFMF of it, and
# on a material from a photograph (gimp-data's walnut as albedo and relief) where gimp-data is installed.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
example_simulate(${BTFX} ${WORK}/leather)
example_run(out ${EXAMPLE} ${WORK}/leather/reference.btf)
example_run(_out ${BTFX} convert ${WORK}/leather/reference.btf ${WORK}/leather_dfmf.btf --format dfmf)
example_run(out_dfmf ${EXAMPLE} ${WORK}/leather_dfmf.btf)
set(photo /usr/share/gimp/2.0/patterns/Wood/walnut.pat)
if(EXISTS ${photo})
  file(REMOVE_RECURSE ${WORK}/photo)
  example_run(_out ${BTFX} simulate --material photo --photo ${photo} --size 32 --sample-size 16 --k 8 --out ${WORK}/photo)
  example_run(out_photo ${EXAMPLE} ${WORK}/photo/reference.btf)
endif()
foreach(o out out_dfmf out_photo)
  if(DEFINED ${o} AND NOT ${o} MATCHES "Mitsuba-3-style BSDF: .* ok\npbrt-v4-style BxDF: .* ok")
    message(FATAL_ERROR "renderer_plugins did not pass both plugins:\n${${o}}")
  endif()
endforeach()
