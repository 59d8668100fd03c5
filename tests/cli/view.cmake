# btfx view in a real browser: headless Chromium (software WebGL2 through SwiftShader) renders the viewer page at
# fixed light and view settings given in the URL, and each screenshot must look like `btfx render` of the same
# settings (SSIM of the 8-bit sRGB luma ≥ 0.97, `btfx ssim`); a drag on the canvas must move the light to where the
# pointer is and change the picture as the CPU renderer says. Skipped (ctest SKIP_REGULAR_EXPRESSION) when no
# Chromium is installed: scripts/install-deps installs Debian's `chromium`.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)

find_program(CHROMIUM NAMES chromium chromium-browser google-chrome)
if(NOT CHROMIUM)
  message(STATUS "BTFX_SKIPPED: no Chromium found (install the Debian package chromium: scripts/install-deps)")
  return()
endif()

btfx(simulate --material woven_cloth --size 48 --sample-size 16 --k 8 --out ${WORK}/sim)
set(ref ${WORK}/sim/reference.btf)
btfx(view ${ref} --out ${WORK}/viewer)
foreach(f index.html btf_a.js)
  if(NOT EXISTS ${WORK}/viewer/${f})
    message(FATAL_ERROR "btfx view wrote no ${f}")
  endif()
endforeach()
# The level of detail asked for is the one written.
btfx(view ${ref} --out ${WORK}/viewer_lod --components 4 --mip 1)
if(NOT out MATCHES "a: 4 of 8 components, mip 1 \\(24x24\\)")
  message(FATAL_ERROR "btfx view --components 4 --mip 1 printed:\n${out}")
endif()
expect_failure("--budget-mb must be positive" view ${ref} --out ${WORK}/viewer_bad --budget-mb 0)
file(READ ${WORK}/viewer/index.html page)
if(page MATCHES "https?://")
  message(FATAL_ERROR "the viewer page names a network address; it must work offline")
endif()
set(page_url "file://${WORK}/viewer/index.html")

set(run 0)
# chromium(ARGS...): one headless Chromium with a fresh profile; stdout in `out`.
function(chromium)
  math(EXPR n "${run} + 1")
  set(run ${n} PARENT_SCOPE)
  execute_process(COMMAND ${CHROMIUM} --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader
                          --disable-gpu-sandbox --disable-background-networking --disable-component-update --disable-sync
                          --no-first-run --no-default-browser-check --disable-dev-shm-usage
                          --disable-features=OptimizationGuideModelDownloading --user-data-dir=${WORK}/profile_${n}
                          --virtual-time-budget=5000 ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 180)
  file(REMOVE_RECURSE ${WORK}/profile_${n})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "chromium ${ARGN} failed (${rc}):\n${e}")
  endif()
  set(out "${o}" PARENT_SCOPE)
endfunction()
# shoot(PNG W H HASH): a screenshot of the page with a W × H canvas in its top-left corner and the URL fragment HASH
# (the viewer's settings). Headless Chromium's viewport is shorter than its window (by 88 px in Chromium 156), so
# the window is taller and `btfx ssim --crop` compares the corner.
function(shoot png w h hash)
  math(EXPR wh "${h} + 200")
  chromium(--window-size=${w},${wh} --screenshot=${png} "${page_url}#shot&size=${w},${h}&${hash}")
  if(NOT EXISTS ${png})
    message(FATAL_ERROR "chromium wrote no screenshot ${png}")
  endif()
  set(run ${run} PARENT_SCOPE)
endfunction()
# expect_alike(SHOT B MIN): SSIM(the corner of SHOT the size of B, B) ≥ MIN; the SSIM in `ssim`, the mean luma of
# each in `luma_a`, `luma_b`.
function(expect_alike a b min)
  btfx(ssim ${a} ${b} --crop)
  btfx_value(ssim s)
  btfx_value(mean_luma_a la)
  btfx_value(mean_luma_b lb)
  if(s LESS ${min})
    message(FATAL_ERROR "${a} and ${b}: SSIM ${s} < ${min}")
  endif()
  set(ssim ${s} PARENT_SCOPE)
  set(luma_a ${la} PARENT_SCOPE)
  set(luma_b ${lb} PARENT_SCOPE)
endfunction()

# The page must say it rendered (the title changes only after the first frame) and show the light.
chromium(--dump-dom "${page_url}#light=45,90")
if(NOT out MATCHES "<title>btfx view: rendered</title>")
  string(REGEX MATCH "<p id=\"msg\">[^<]*" msg "${out}")
  message(FATAL_ERROR "the viewer did not render: ${msg}")
endif()
if(NOT out MATCHES "θ 45.0°, φ 90.0°")
  message(FATAL_ERROR "the page does not show the light θ 45°, φ 90°")
endif()

# The same settings in both renderers: the plane from above (2 pixels per texel), seen obliquely, and a sphere.
foreach(case "plane_top;--light 45,90 --size 96;light=45,90"
             "plane_oblique;--light 60,0 --view 45,180 --size 96 --angular nearest;light=60,0&view=45,180&angular=nearest"
             "sphere;--light 30,135 --shape sphere --size 96 --supersampling 1;light=30,135&shape=sphere")
  list(GET case 0 name)
  list(GET case 1 cpu_args)
  list(GET case 2 hash)
  separate_arguments(cpu_args)
  btfx(render ${ref} ${cpu_args} --exposure auto --out ${WORK}/${name}_cpu.png)
  string(REGEX MATCH "exposure ([0-9.eE+-]+)" m "${out}")
  set(exposure ${CMAKE_MATCH_1})
  shoot(${WORK}/${name}_browser.png 96 96 "${hash}&exposure=${exposure}")
  expect_alike(${WORK}/${name}_browser.png ${WORK}/${name}_cpu.png 0.97)
  message(STATUS "${name}: SSIM(browser, btfx render) = ${ssim}")
endforeach()

# Drag the light: from the middle of the canvas to (24, 48), half way to the left rim of a camera from above, is
# θ 30°, φ 180°. The page reports where the light went; the CPU renders there and the browser's picture must match
# it, differ from the one before the drag, and change its brightness the way the CPU's does.
set(drag "light=45,90&drag=48,48,24,48")
chromium(--window-size=96,296 --dump-dom "${page_url}#shot&size=96,96&${drag}")
string(REGEX MATCH "data-theta=\"([0-9.eE+-]+)\" data-phi=\"([0-9.eE+-]+)\"" m "${out}")
if(NOT m)
  string(REGEX MATCH "data-phi=\"([0-9.eE+-]+)\" data-theta=\"([0-9.eE+-]+)\"" m "${out}")
  set(theta ${CMAKE_MATCH_2})
  set(phi ${CMAKE_MATCH_1})
else()
  set(theta ${CMAKE_MATCH_1})
  set(phi ${CMAKE_MATCH_2})
endif()
if(NOT m OR theta LESS 29.5 OR theta GREATER 30.5 OR NOT (phi GREATER 179.5 OR phi LESS -179.5))
  message(FATAL_ERROR "after the drag the light is at θ '${theta}', φ '${phi}', expected 30°, ±180°")
endif()
btfx(render ${ref} --light 45,90 --size 96 --exposure 1.5 --out ${WORK}/before_cpu.png)
btfx(render ${ref} --light ${theta},${phi} --size 96 --exposure 1.5 --out ${WORK}/after_cpu.png)
shoot(${WORK}/after_browser.png 96 96 "${drag}&exposure=1.5")
expect_alike(${WORK}/after_browser.png ${WORK}/after_cpu.png 0.97)
set(after_ssim ${ssim})
set(browser_luma ${luma_a})
set(cpu_after_luma ${luma_b})
expect_alike(${WORK}/after_browser.png ${WORK}/before_cpu.png 0)
if(NOT ssim LESS 0.9)
  message(FATAL_ERROR "after the drag the browser's picture still looks like the CPU's before it (SSIM ${ssim} ≥ 0.9)")
endif()
btfx(ssim ${WORK}/before_cpu.png ${WORK}/after_cpu.png)
btfx_value(mean_luma_a cpu_before_luma)
if(cpu_after_luma GREATER cpu_before_luma)
  set(cpu_brighter 1)
else()
  set(cpu_brighter 0)
endif()
if(browser_luma GREATER cpu_before_luma)
  set(browser_brighter 1)
else()
  set(browser_brighter 0)
endif()
if(NOT cpu_brighter EQUAL browser_brighter)
  message(FATAL_ERROR "the drag changed the mean luma from ${cpu_before_luma} to ${browser_luma} in the browser, to ${cpu_after_luma} on the CPU")
endif()
message(STATUS "drag: SSIM(after, CPU after) = ${after_ssim}, SSIM(after, CPU before) = ${ssim}; mean luma ${cpu_before_luma} -> ${browser_luma} (CPU ${cpu_after_luma})")

# Two BTFs: the reference and a 4-component version of it, split, with the per-texel error overlay. The page must
# render; its screenshot with the controls is the one in docs/viewer.md.
btfx(convert ${ref} ${WORK}/k4.btf --k 4)
btfx(view ${ref} ${WORK}/k4.btf --out ${WORK}/viewer)
foreach(f btf_a.js btf_b.js)
  if(NOT EXISTS ${WORK}/viewer/${f})
    message(FATAL_ERROR "btfx view A B wrote no ${f}")
  endif()
endforeach()
chromium(--dump-dom "${page_url}#light=40,120&overlay=1")
if(NOT out MATCHES "<title>btfx view: rendered</title>")
  message(FATAL_ERROR "the two-BTF viewer did not render")
endif()
chromium(--window-size=900,520 --screenshot=${WORK}/viewer_screenshot.png "${page_url}#light=35,135&shape=sphere&size=400,400&exposure=1.6")
if(NOT EXISTS ${WORK}/viewer_screenshot.png)
  message(FATAL_ERROR "no screenshot of the two-BTF viewer")
endif()
message(STATUS "${run} Chromium runs")
