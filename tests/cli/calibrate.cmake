# btfx calibrate on a simulated ColorChecker scan (sim:colour_checker), then the calibration, registration and
# resampling of raw scans from the simulated flatbed (sim:leather) in btfx extrapolate, with its debug pictures.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)

btfx(scan --device sim:colour_checker --dpi 300 --out ${WORK}/chart.png)
btfx(calibrate --scan ${WORK}/chart.png --out ${WORK}/calib.json)
file(READ ${WORK}/calib.json json)
# The simulated scanner's response is Table 1b: m and γ within 1 %, o within ±0.002.
set(o_true 0.01 0.01 0.00)
set(m_true 1.18 1.14 1.10)
set(g_true 1.71 1.83 1.89)
foreach(c 0 1 2)
  string(JSON o GET "${json}" offset ${c})
  string(JSON m GET "${json}" multiplier ${c})
  string(JSON g GET "${json}" gamma ${c})
  list(GET o_true ${c} ot)
  list(GET m_true ${c} mt)
  list(GET g_true ${c} gt)
  # CMake has no floating-point arithmetic: awk compares (tolerance in millionths, relative for m and γ).
  foreach(pair "o;${o};${ot};2000;0" "m;${m};${mt};10000;1" "g;${g};${gt};10000;1")
    list(GET pair 0 name)
    list(GET pair 1 got)
    list(GET pair 2 want)
    list(GET pair 3 tol)
    list(GET pair 4 rel)
    execute_process(COMMAND awk "BEGIN { d = (${got}) - (${want}); if (${rel}) d = d / (${want}); if (d < 0) d = -d; exit (d * 1e6 <= ${tol}) ? 0 : 1 }"
                    RESULT_VARIABLE bad)
    if(bad)
      message(FATAL_ERROR "channel ${c}: ${name} = ${got}, expected ${want} (tolerance ${tol} millionths)\n${json}")
    endif()
  endforeach()
endforeach()

# A flat "chart" and an unreadable calib.json are one-line errors.
btfx(scan --device sim:leather:ideal --dpi 50 --area 0,0,2,2 --out ${WORK}/tiny.png)
expect_failure("too small|no chart found" calibrate --scan ${WORK}/tiny.png --out ${WORK}/bad.json)
if(EXISTS ${WORK}/bad.json)
  message(FATAL_ERROR "a failed calibration left calib.json behind")
endif()

# Raw scans at 600 dpi of the simulated material, every scanner effect on, into extrapolate.
btfx(simulate --size 128 --sample-size 32 --k 8 --out ${WORK}/sim)
btfx(scan-set --device sim:leather --dpi 600 --out ${WORK}/raw)
scan_files(raw ${WORK}/raw)
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/calib.json --register --scan-dpi 600
     --debug-dir ${WORK}/debug --out ${WORK}/out.btf --report ${WORK}/report.json)
if(NOT out MATCHES "registered scan 90 deg: rotation")
  message(FATAL_ERROR "extrapolate did not report the registration:\n${out}")
endif()
foreach(f aligned_0.png aligned_90.png aligned_180.png aligned_270.png histograms_r.png histograms_g.png histograms_b.png
          descriptors_scans.png descriptors_sample.png registration.png)
  if(NOT EXISTS ${WORK}/debug/${f})
    message(FATAL_ERROR "--debug-dir did not write ${f}")
  endif()
endforeach()
file(READ ${WORK}/report.json report)
string(JSON corr GET "${report}" registration scans 2 feature_correlation)
string(JSON width GET "${report}" width)
if(width LESS 110 OR width GREATER 128)
  message(FATAL_ERROR "registered output is ${width} texels wide, expected the 128-texel sample less a small crop:\n${report}")
endif()
message(STATUS "registration feature correlation of scan 180: ${corr}, output width ${width}")

# --max-shift MM bounds the exhaustive search over shifts: twice the largest shift found above registers the scans
# the same way
# (every shift within 0.25 px); zero, half the scan or more, and --max-shift without --register are refused.
set(shifts "")
foreach(o 1 2 3)
  foreach(axis dx_px dy_px)
    string(JSON d GET "${report}" registration scans ${o} ${axis})
    list(APPEND shifts ${d})
  endforeach()
endforeach()
string(REPLACE ";" " " shifts_text "${shifts}")
execute_process(COMMAND awk "BEGIN { n = split(\"${shifts_text}\", d, \" \"); m = 0; for (i = 1; i <= n; ++i) { a = d[i] < 0 ? -d[i] : d[i]; if (a > m) m = a }; mm = 2 * m * 25.4 / 600; printf \"%.3f\", mm < 0.5 ? 0.5 : mm }"
                OUTPUT_VARIABLE max_shift)
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/calib.json --register --scan-dpi 600
     --max-shift ${max_shift} --out ${WORK}/bounded.btf --report ${WORK}/bounded.json)
file(READ ${WORK}/bounded.json bounded)
set(i 0)
foreach(o 1 2 3)
  foreach(axis dx_px dy_px)
    string(JSON d GET "${bounded}" registration scans ${o} ${axis})
    list(GET shifts ${i} d0)
    math(EXPR i "${i} + 1")
    execute_process(COMMAND awk "BEGIN { e = (${d}) - (${d0}); exit (e < 0.25 && e > -0.25) ? 0 : 1 }" RESULT_VARIABLE moved)
    if(moved)
      message(FATAL_ERROR "--max-shift ${max_shift} moved scan ${o}'s ${axis} from ${d0} to ${d} px")
    endif()
  endforeach()
endforeach()
message(STATUS "--max-shift ${max_shift} mm: the same registration (shifts ${shifts})")
expect_failure("--max-shift must be a positive number of mm" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw}
               --register --scan-dpi 600 --max-shift 0 --out ${WORK}/x.btf)
expect_failure("--max-shift 1000 mm is at least half the scans' shorter side" extrapolate --sample ${WORK}/sim/sample.btf
               --scans ${raw} --register --scan-dpi 600 --max-shift 1000 --out ${WORK}/x.btf)
expect_failure("--max-shift needs --register" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --scan-dpi 600
               --max-shift 2 --out ${WORK}/x.btf)

# --same-light always: registration's same-light pass refines every scan of this leather, whose hue registers it
# by default (the report's cue); the option needs --register and one of auto, always, never.
string(JSON cue GET "${report}" registration cue)
if(NOT cue STREQUAL "hue")
  message(FATAL_ERROR "leather registered by default on '${cue}', expected hue")
endif()
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/calib.json --register --scan-dpi 600
     --same-light always --out ${WORK}/same_light.btf --report ${WORK}/same_light.json)
file(READ ${WORK}/same_light.json same_light)
string(JSON cue GET "${same_light}" registration cue)
if(NOT cue STREQUAL "same-light")
  message(FATAL_ERROR "--same-light always registered leather on '${cue}', expected same-light")
endif()
expect_failure("--same-light must be auto, always or never" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw}
               --register --scan-dpi 600 --same-light sometimes --out ${WORK}/x.btf)
expect_failure("--same-light needs --register" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --scan-dpi 600
               --same-light always --out ${WORK}/x.btf)

# The same raw scans with --repair-defocus: the simulated flatbed's defocused corner (sim:leather has one) is
# found in some scan, counted in the report, and the run still writes its output.
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/calib.json --register --scan-dpi 600
     --repair-defocus --out ${WORK}/repaired.btf --report ${WORK}/repaired.json)
if(NOT out MATCHES "defocus repair, scan 0 deg: [0-9]+ texels")
  message(FATAL_ERROR "extrapolate --repair-defocus did not report the repair:\n${out}")
endif()
file(READ ${WORK}/repaired.json repaired)
set(repaired_total 0)
foreach(o 0 1 2 3)
  string(JSON n GET "${repaired}" registration scans ${o} defocus_repaired_texels)
  math(EXPR repaired_total "${repaired_total} + ${n}")
endforeach()
if(repaired_total LESS 1)
  message(FATAL_ERROR "--repair-defocus found no defocused texels in scans with a simulated defocus:\n${repaired}")
endif()
message(STATUS "defocus repair: ${repaired_total} texels over the four scans")
# --fine-descriptors: the surface descriptor's L* from the 600 dpi scans; with it the output differs from the
# same run on the texels' L*.
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/calib.json --register --scan-dpi 600
     --repair-defocus --ws 1 --out ${WORK}/texel_l.btf)
btfx(extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/calib.json --register --scan-dpi 600
     --repair-defocus --ws 1 --fine-descriptors --out ${WORK}/fine_l.btf --report ${WORK}/fine_l.json)
file(READ ${WORK}/fine_l.json fine_report)
string(JSON fine_flag GET "${fine_report}" parameters fine_descriptors)
file(SHA256 ${WORK}/texel_l.btf h_texel)
file(SHA256 ${WORK}/fine_l.btf h_fine)
if(NOT fine_flag STREQUAL "ON" AND NOT fine_flag STREQUAL "true")
  message(FATAL_ERROR "the report does not say fine_descriptors: ${fine_flag}\n${fine_report}")
endif()
if(h_texel STREQUAL h_fine)
  message(FATAL_ERROR "--fine-descriptors gave the same output as the texels' L*")
endif()
expect_failure("--fine-descriptors needs --ws > 0" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --register
               --scan-dpi 600 --fine-descriptors --out ${WORK}/x.btf)
expect_failure("--fine-descriptors needs --scan-dpi" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --ws 1
               --fine-descriptors --out ${WORK}/x.btf)
expect_failure("--repair-defocus needs --register" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --scan-dpi 600
               --repair-defocus --out ${WORK}/x.btf)

expect_failure("--register needs --scan-dpi" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --register --out ${WORK}/x.btf)
file(WRITE ${WORK}/broken.json "{\"offset\": [0, 0], \"multiplier\": [1, 1, 1], \"gamma\": [1, 1, 1]}")
expect_failure("offset.*3 numbers" extrapolate --sample ${WORK}/sim/sample.btf --scans ${raw} --calibration ${WORK}/broken.json --out ${WORK}/x.btf)
if(EXISTS ${WORK}/x.btf)
  message(FATAL_ERROR "a failed extrapolation left its output behind")
endif()
