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

# --method knn: K-nearest regression through the pipeline. K = 1 in the Euclidean metric at Eq. 6's R = 0, colour
# only, without the residual model writes Eq. 6's eigen-texture rows (the same e); the default (K = 4, learned
# metric, R = 1 with the surface descriptor, residual model) is within the bounds; its options need the method.
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --method knn --neighbours 1 --metric euclidean
     --residual off --radius 0 --ws 0 --out ${WORK}/k1.btf)
btfx(error ${ref} ${WORK}/k1.btf --no-perceptual)
btfx_value(relative_error_percent e_k1)
if(NOT e_k1 STREQUAL e)
  message(FATAL_ERROR "--method knn --neighbours 1 should equal Eq. 6: e ${e_k1} vs ${e}")
endif()
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --method knn --out ${WORK}/k4.btf --report ${WORK}/k4.json)
btfx(error ${ref} ${WORK}/k4.btf --no-perceptual)
btfx_value(relative_error_percent e_k4)
if(NOT oracle LESS e_k4 OR NOT e_k4 LESS random)
  message(FATAL_ERROR "K = 4 outside the bounds: oracle ${oracle}, K-nearest ${e_k4}, random ${random}")
endif()
file(READ ${WORK}/k4.json report)
if(NOT report MATCHES "\"method\": \"knn\"" OR NOT report MATCHES "\"metric\": \"learned\""
   OR NOT report MATCHES "\"residual\": true" OR NOT report MATCHES "\"radius\": 1")
  message(FATAL_ERROR "the report does not name the method:\n${report}")
endif()
expect_failure("--neighbours, --bandwidth, --metric and --residual need --method knn"
               extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --neighbours 3 --out ${WORK}/x.btf)
expect_failure("--bandwidth must be a finite number"
               extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --method knn --bandwidth -1 --out ${WORK}/x.btf)
expect_failure("--metric must be learned or euclidean"
               extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --method knn --metric cosine --out ${WORK}/x.btf)
expect_failure("--residual must be on or off"
               extrapolate --sample ${WORK}/sim/sample.btf --scans ${scans} --method knn --residual maybe --out ${WORK}/x.btf)
