# btfx simulate --material photo (a gimp-data photograph as albedo and relief) and btfx error --sample's bounds:
# the copy oracle below the extrapolation, the extrapolation below the random copy; detail_ratio near 1 for Eq. 6.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)

set(photo /usr/share/gimp/2.0/patterns/Fabric/burlap.pat)
if(NOT EXISTS ${photo})
  message(STATUS "gimp-data is not installed (scripts/install-deps installs it): skipped")
  return()
endif()
btfx(simulate --material photo --photo ${photo} --photo-scale 0.75 --size 48 --sample-size 24 --k 6 --out ${WORK}/sim)
set(ref ${WORK}/sim/reference.btf)
scan_files(scans ${WORK}/sim)
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --out ${WORK}/out.btf)
btfx(error ${ref} ${WORK}/out.btf --sample ${WORK}/sim/sample.btf)
btfx_value(relative_error_percent e)
btfx_value(copy_oracle_percent oracle)
btfx_value(random_copy_percent random)
btfx_value(detail_ratio detail)
if(NOT oracle LESS e OR NOT e LESS random)
  message(FATAL_ERROR "bounds out of order: oracle ${oracle}, Eq. 6 ${e}, random ${random}")
endif()
if(detail LESS 0.5 OR detail GREATER 2)
  message(FATAL_ERROR "Eq. 6 copies texels, so it keeps the detail; detail_ratio ${detail}")
endif()

# --photo only with --material photo; a missing photo names the file.
expect_failure("--photo needs --material photo" simulate --material leather --photo ${photo} --out ${WORK}/x)
expect_failure("missing.pat" simulate --material photo --photo ${WORK}/missing.pat --out ${WORK}/y)
