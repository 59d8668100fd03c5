# btfx-mpi extrapolate on 1, 2 and 3 ranks writes the one-process file byte for byte (SHA-256), for an FMF and a
# DFMF sample, R = 1 with surface descriptors (a halo across the ranks' tile ranges) and with a report; the
# refusals of a distributed job; a rank that fails or is killed ends the job with the rank named and no output.
include(${CMAKE_CURRENT_LIST_DIR}/common_mpi.cmake)

btfx(simulate --material leather --size 45 --sample-size 16 --k 6 --out ${WORK}/sim)
scan_files(scans ${WORK}/sim)
set(job --sample ${WORK}/sim/sample.btf --scans ${scans} --radius 1 --ws 1 --tile-size 7 --quiet)
btfx(extrapolate ${job} --out ${WORK}/one.btf --report ${WORK}/one.json)
file(SHA256 ${WORK}/one.btf h_one)
foreach(n 1 2 3)
  btfx_mpi(${n} extrapolate ${job} --threads 1 --out ${WORK}/mpi${n}.btf --report ${WORK}/mpi${n}.json)
  if(NOT out MATCHES "49 tiles on ${n} ranks")
    message(FATAL_ERROR "btfx-mpi does not say it ran 49 tiles on ${n} ranks:\n${out}")
  endif()
  file(SHA256 ${WORK}/mpi${n}.btf h)
  if(NOT h STREQUAL h_one)
    message(FATAL_ERROR "btfx-mpi on ${n} ranks wrote a file that differs from btfx's")
  endif()
  # The report: the whole job's distances (the map gathered on rank 0, byte for byte btfx's), the rank count.
  file(SHA256 ${WORK}/mpi${n}.match_distance.pfm hm)
  file(SHA256 ${WORK}/one.match_distance.pfm hm_one)
  file(READ ${WORK}/mpi${n}.json report)
  if(NOT hm STREQUAL hm_one OR NOT report MATCHES "\"ranks\": *${n}" OR NOT report MATCHES "\"count\": *49")
    message(FATAL_ERROR "the report of ${n} ranks is not the whole job's:\n${report}")
  endif()
endforeach()

# PFM and 16-bit PNG scans and a row-local preparation: each rank reads only its rows (plus the halo; PNG decoded
# row by row) and the ranks measure the statistics together; still btfx's file byte for byte. 160 rows are 3 bands
# of the statistics.
btfx(simulate --material leather --size 160 --sample-size 16 --k 6 --out ${WORK}/tall)
foreach(ext pfm png)
  set(tall ${WORK}/tall/scan_000.${ext} ${WORK}/tall/scan_090.${ext} ${WORK}/tall/scan_180.${ext}
           ${WORK}/tall/scan_270.${ext})
  set(rjob --sample ${WORK}/tall/sample.btf --scans ${tall} --radius 2 --ws 1 --wc 4 --tile-size 16 --quiet)
  btfx(extrapolate ${rjob} --out ${WORK}/rows_one.btf --report ${WORK}/rows_one.json)
  file(SHA256 ${WORK}/rows_one.btf h_rows)
  file(SHA256 ${WORK}/rows_one.match_distance.pfm hm_rows)
  foreach(n 1 2 3)
    btfx_mpi(${n} extrapolate ${rjob} --threads 1 --out ${WORK}/rows${n}.btf --report ${WORK}/rows${n}.json)
    file(SHA256 ${WORK}/rows${n}.btf h)
    file(SHA256 ${WORK}/rows${n}.match_distance.pfm hm)
    if(NOT h STREQUAL h_rows OR NOT hm STREQUAL hm_rows)
      message(FATAL_ERROR "btfx-mpi on ${n} ranks with row shares of ${ext} scans wrote another file than btfx")
    endif()
    string(REGEX MATCH "rank 0 read scan rows 0 to ([0-9]+) of 160" m "${out}")
    if(NOT m OR (n GREATER 1 AND CMAKE_MATCH_1 GREATER 130))
      message(FATAL_ERROR "rank 0 of ${n} should read only its rows of the ${ext} scans:\n${out}")
    endif()
  endforeach()
endforeach()

# Without --threads each rank takes its share of the node's cores; the file is the same.
btfx_mpi(2 extrapolate ${job} --out ${WORK}/auto.btf)
file(SHA256 ${WORK}/auto.btf h)
if(NOT h STREQUAL h_one OR NOT out MATCHES "on 2 ranks, 1 threads each")
  message(FATAL_ERROR "btfx-mpi without --threads: another file, or not one thread per rank on 2 cores:\n${out}")
endif()

# DFMF: one eigen-texture block per channel, each written by all ranks.
btfx(convert ${WORK}/sim/sample.btf ${WORK}/sample.dfmf.btf --format dfmf)
set(djob --sample ${WORK}/sample.dfmf.btf --scans ${scans} --tile-size 10 --quiet)
btfx(extrapolate ${djob} --out ${WORK}/d_one.btf)
btfx_mpi(3 extrapolate ${djob} --threads 1 --out ${WORK}/d_mpi.btf)
file(SHA256 ${WORK}/d_one.btf h_d_one)
file(SHA256 ${WORK}/d_mpi.btf h_d_mpi)
if(NOT h_d_one STREQUAL h_d_mpi)
  message(FATAL_ERROR "btfx-mpi's DFMF differs from btfx's")
endif()

# Refusals, the same message once (rank 0), nothing written.
expect_mpi_failure(2 "--tiles: btfx-mpi splits the tiles by rank" extrapolate ${job} --tiles 1/2 --out ${WORK}/bad.btf)
expect_mpi_failure(2 "--method texture-optimisation extrapolates the whole output" extrapolate ${job}
                   --method texture-optimisation --out ${WORK}/bad.btf)
expect_mpi_failure(2 "every rank failed; rank 0: the output .* is the input" extrapolate ${job} --out ${WORK}/sim/sample.btf)
expect_mpi_failure(2 "missing --sample" extrapolate --scans ${scans} --out ${WORK}/bad.btf)
string(REGEX MATCHALL "btfx-mpi: error" said "${err}")
list(LENGTH said times)
if(NOT times EQUAL 1)
  message(FATAL_ERROR "an agreed error should be printed once, not ${times} times:\n${err}")
endif()
expect_mpi_failure(2 "cannot create .*check the folder exists" extrapolate ${job} --out ${WORK}/no/such/out.btf)

# Faults: rank 1 fails after its first tile (an I/O error), or is killed; the job fails naming rank 1, and
# neither the output nor its temporary is left.
set(ENV{BTFX_MPI_INJECT} "1:throw")
expect_mpi_failure(3 "write .*bad.btf: rank 1 of 3 failed: injected failure" extrapolate ${job} --threads 1
                   --out ${WORK}/bad.btf)
set(ENV{BTFX_MPI_INJECT} "1:kill")
expect_mpi_failure(2 "rank 1" extrapolate ${job} --threads 1 --out ${WORK}/killed.btf)
unset(ENV{BTFX_MPI_INJECT})
require_no_output(${WORK}/bad.btf ${WORK}/bad.btf.tmp* ${WORK}/killed.btf)
btfx(error ${WORK}/sim/reference.btf ${WORK}/mpi3.btf --no-perceptual)
