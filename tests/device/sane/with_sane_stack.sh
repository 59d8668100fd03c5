#!/bin/sh
# Runs "$@" against a private SANE stack (docs/sane.md#tests): SANE_CONFIG_DIR folders of its own (nothing in /etc
# is read or edited), the `test` backend locally and through a saned that this script starts on 127.0.0.1:6566
# and stops by its PID on exit, also when the command fails or the script is interrupted.
# In a private network namespace when `unshare --net` works, so parallel runs and other users never share the port.
set -u
if [ -z "${BTFX_SANE_NETNS:-}" ] && command -v ip >/dev/null && unshare --net true 2>/dev/null; then
  BTFX_SANE_NETNS=1 exec unshare --net "$0" "$@"
fi
if [ "${BTFX_SANE_NETNS:-}" = 1 ]; then
  ip link set lo up || exit 1
fi
command -v saned >/dev/null || { echo "with_sane_stack: saned not found (apt-get install sane-utils)" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/btfx-sane.XXXXXX") || exit 1
pid=
cleanup() {
  if [ -n "$pid" ]; then
    # saned's per-connection children first (found by parent PID in /proc: procps may not be installed)
    for child in $(awk -v p="$pid" '$2 == "(saned)" && $4 == p { print $1 }' /proc/[0-9]*/stat 2>/dev/null); do
      kill "$child" 2>/dev/null
    done
    sleep 0.2  # let saned reap them, so no zombie is left to init
    kill "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 129' HUP
trap 'exit 130' INT
trap 'exit 143' TERM

mkdir "$work/daemon" "$work/client"
# geometry_max 300: the default 200 mm glass is smaller than Letter/A4; quant 0 so any size in mm is taken as is.
printf 'number_of_devices 2\ngeometry_max 300.0\ngeometry_quant 0.0\n' > "$work/daemon/test.conf"
printf 'test\n' > "$work/daemon/dll.conf"
printf '127.0.0.1\n' > "$work/daemon/saned.conf"
cp "$work/daemon/test.conf" "$work/client/test.conf"
printf 'test\nnet\n' > "$work/client/dll.conf"
printf 'connect_timeout = 5\n127.0.0.1\n' > "$work/client/net.conf"

SANE_CONFIG_DIR="$work/daemon" saned -l -e -d 3 -b 127.0.0.1 -p 6566 2> "$work/saned.log" &
pid=$!
tries=0
until grep -q "waiting for control connection" "$work/saned.log" 2>/dev/null; do
  tries=$((tries + 1))
  if [ "$tries" -gt 100 ] || ! kill -0 "$pid" 2>/dev/null; then
    echo "with_sane_stack: saned did not start (port 6566 in use?):" >&2
    cat "$work/saned.log" >&2
    exit 1
  fi
  sleep 0.05
done

# libsane's `test` backend can deadlock when its reader thread exits (in the non-blocking read case:
# sane_test_read → sanei_thread_waitpid → pthread_join, the thread stuck in glibc's tcache_thread_shutdown on a
# malloc arena lock nobody holds; docs/sane.md). Not ours to fix: a run that hangs is stopped after
# BTFX_SANE_HANG_SECONDS (default 50; tests/CMakeLists.txt sets 20, and 25 under the sanitizers: a whole run takes
# ~6 s, ~7 s under clang's ASan) and run again, up to four times in all (ctest allows 300 s), saying so.
hang=${BTFX_SANE_HANG_SECONDS:-50}
attempt() { SANE_CONFIG_DIR="$work/client" BTFX_SANE_STACK=1 timeout "$hang" "$@"; }
attempt "$@"
rc=$?
n=1
while [ "$rc" -eq 124 ] && [ "$n" -lt 4 ]; do
  n=$((n + 1))
  echo "with_sane_stack: the run hung for $hang s (libsane test backend thread-exit deadlock); attempt $n of 4" >&2
  attempt "$@"
  rc=$?
done
if [ "$rc" -ne 0 ]; then
  echo "with_sane_stack: saned log:" >&2
  tail -n 40 "$work/saned.log" >&2
fi
exit "$rc"
