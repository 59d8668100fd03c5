#!/bin/sh
# Regenerates the tutorial's pictures (docs/tutorial.md) from `btfx demo`.
# Usage: docs/images/regenerate-tutorial.sh [BUILD_DIR]   (default: build)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
btfx=${1:-build}/examples/btfx
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$btfx" demo --out "$out/demo" >/dev/null
cp "$out/demo/preview_sample.png" "$here/tutorial_sample.png"
cp "$out/demo/preview_scan_000.png" "$here/tutorial_scan_000.png"
cp "$out/demo/preview_scan_090.png" "$here/tutorial_scan_090.png"
cp "$out/demo/view_0.png" "$here/tutorial_view.png"
cp "$out/demo/sphere.png" "$here/tutorial_sphere.png"
cp "$out/demo/cylinder.png" "$here/tutorial_cylinder.png"
cp "$out/demo/error_map.png" "$here/tutorial_error_map.png"
cp "$out/demo/match_distance.png" "$here/tutorial_match_distance.png"
# The tutorial's `btfx render` command, on the demo's extrapolation.
"$btfx" render "$out/demo/extrapolated.btf" --shape sphere --light 45,135+30,-60,0.3 --size 256 --exposure auto \
  --out "$here/tutorial_render.png" >/dev/null 2>&1
echo "wrote the tutorial pictures into $here"
