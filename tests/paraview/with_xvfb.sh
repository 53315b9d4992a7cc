#!/bin/sh
# Runs COMMAND... with DISPLAY set to a private Xvfb server (ParaView's Debian build renders
# through X only). Xvfb picks a free display itself and reports it once it accepts connections
# (-displayfd), which avoids xvfb-run's race between two servers choosing the same number.
# -noreset: an X server resets when its last client disconnects, and a connection made during
# the reset fails; pvpython opens and closes a connection to probe OpenGL before it opens the
# one it renders with, so without -noreset it aborted ("bad X server connection") in about
# one run of eight on the project's machine, and a loop of xcb_connect/xcb_disconnect failed
# in 78 of 200 connections (0 of 200 with -noreset).
#   with_xvfb.sh XVFB COMMAND...
set -eu
xvfb=$1
shift
dir=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT INT TERM
"$xvfb" -displayfd 3 -screen 0 1600x1200x24 -nolisten tcp -noreset 3>"$dir/display" 2>"$dir/log" &
pid=$!
for _ in $(seq 300); do
  [ -s "$dir/display" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$dir/log" >&2; echo "with_xvfb.sh: Xvfb did not start" >&2; exit 1; }
  sleep 0.1
done
[ -s "$dir/display" ] || { echo "with_xvfb.sh: Xvfb gave no display in 30 s" >&2; exit 1; }
DISPLAY=:$(cat "$dir/display")
export DISPLAY
status=0
"$@" || status=$?
if [ "$status" -ne 0 ]; then
  kill -0 "$pid" 2>/dev/null || echo "with_xvfb.sh: Xvfb (display $DISPLAY) is no longer running" >&2
  cat "$dir/log" >&2
fi
exit "$status"
