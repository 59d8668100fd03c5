#!/bin/sh
# Regenerates the pictures of docs/rendering.md#filtering: a BTF made from a walnut photograph (gimp-data) on a
# plane to the horizon, rendered unfiltered, mip-filtered (`--filter mip`) and with 16 x 16 samples per pixel.
# Usage: docs/images/regenerate-filtering.sh [BUILD_DIR]   (default: build)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
btfx=${1:-build}/examples/btfx
photo=/usr/share/gimp/2.0/patterns/Wood/walnut.pat
[ -f "$photo" ] || { echo "regenerate-filtering: $photo not found (Debian package gimp-data)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$btfx" simulate --material photo --photo "$photo" --size 128 --sample-size 32 --k 8 --out "$out/sim" >/dev/null
# The texture is 128 world units across (one per texel) and repeats 256 times: tiles 0.5 units wide, seen from
# 0.6 units above the near edge, looking along the plane.
scene="--repeat 256 --eye 0,-63.5,0.6 --target 0,-55,0 --fov 50 --size 384x192 --light 40,100 --exposure 2"
"$btfx" render "$out/sim/reference.btf" $scene --out "$here/filtering_plain.png" >/dev/null
"$btfx" render "$out/sim/reference.btf" $scene --filter mip --out "$here/filtering_mip.png" >/dev/null
"$btfx" render "$out/sim/reference.btf" $scene --supersampling 16 --out "$here/filtering_supersampled.png" >/dev/null
echo "wrote filtering_{plain,mip,supersampled}.png into $here"
