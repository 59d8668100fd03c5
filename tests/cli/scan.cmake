# btfx scan / scan-set against the SANE test backend (test:0) with a private SANE_CONFIG_DIR: the scan set feeds
# straight into btfx extrapolate; a missing or busy scanner is a one-line message.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
file(MAKE_DIRECTORY ${WORK}/sane ${WORK}/busy)
file(WRITE ${WORK}/sane/dll.conf "test\n")
file(WRITE ${WORK}/sane/test.conf "number_of_devices 1\ngeometry_max 300.0\ntest-picture \"Color pattern\"\n")
file(WRITE ${WORK}/busy/dll.conf "test\n")
file(WRITE ${WORK}/busy/test.conf "read-status-code \"SANE_STATUS_DEVICE_BUSY\"\n")
set(ENV{SANE_CONFIG_DIR} ${WORK}/sane)

set(BTFX_STDIN ${WORK}/enter)

file(WRITE ${WORK}/enter "\n\n\n\n")  # the user presses Enter after turning the sample
btfx(scan --device test:0 --orientation 90 --dpi 50 --area 0,0,20,20 --out ${WORK}/one.png)
btfx(scan-set --device test:0 --dpi 50 --area 0,0,20,20 --out ${WORK}/set)
foreach(f scan_000.png scan_090.png scan_180.png scan_270.png scan_set.json)
  if(NOT EXISTS ${WORK}/set/${f})
    message(FATAL_ERROR "scan-set did not write ${f}")
  endif()
endforeach()
file(READ ${WORK}/set/scan_set.json json)
string(JSON dev GET "${json}" device)
string(JSON depth GET "${json}" scans 2 options options depth)
string(JSON width GET "${json}" scans 3 options delivered width)
if(NOT dev STREQUAL "test:0" OR NOT depth EQUAL 16 OR NOT width EQUAL 39)
  message(FATAL_ERROR "scan_set.json: device ${dev}, depth ${depth}, width ${width}:\n${json}")
endif()
# 16-bit PNG: bit depth byte 24 of the IHDR is 16.
file(READ ${WORK}/set/scan_000.png ihdr OFFSET 24 LIMIT 1 HEX)
if(NOT ihdr STREQUAL "10")
  message(FATAL_ERROR "scan_000.png is not 16-bit (bit depth byte ${ihdr})")
endif()
# The set feeds straight into btfx extrapolate.
btfx(simulate --size 16 --sampling coarse --out ${WORK}/sim)
scan_files(set ${WORK}/set)
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${set} --out ${WORK}/extrapolated.btf)

# Without Enter on stdin the scan set stops cleanly.
file(WRITE ${WORK}/enter "")
expect_failure("stdin closed while waiting for the sample to be turned" scan-set --device test:0 --dpi 50 --area 0,0,5,5 --out ${WORK}/none)
expect_failure("cannot open SANE device 'test:5'.*scanimage -L" scan --device test:5 --dpi 50 --out ${WORK}/x.png)
set(ENV{SANE_CONFIG_DIR} ${WORK}/busy)
expect_failure("SANE device 'test:0'.*SANE_STATUS_DEVICE_BUSY.*busy" scan --device test:0 --dpi 50 --area 0,0,5,5 --out ${WORK}/x.png)
if(EXISTS ${WORK}/x.png OR EXISTS ${WORK}/none)
  message(FATAL_ERROR "a failed scan left an output behind")
endif()
