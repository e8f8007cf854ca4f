#!/usr/bin/env bash
# Runs a command with an X display: the current one if DISPLAY is set, else a private
# Xvfb server on a free display number, stopped afterwards. Exit 77 (CTest "skipped")
# when neither is available. Usage: scripts/with-xvfb.sh COMMAND [ARGS...]; the screen is
# $XVFB_SCREEN (default 1280x1024x24).
set -euo pipefail
if [[ -n ${DISPLAY:-} ]]; then exec "$@"; fi
command -v Xvfb >/dev/null || { echo "Xvfb not installed: skipped"; exit 77; }
for n in $(seq 90 140); do
  [[ -e /tmp/.X$n-lock || -e /tmp/.X11-unix/X$n ]] && continue
  Xvfb ":$n" -screen 0 "${XVFB_SCREEN:-1280x1024x24}" -nolisten tcp >/dev/null 2>&1 &
  pid=$!
  trap 'kill $pid 2>/dev/null || true' EXIT
  for _ in $(seq 50); do [[ -e /tmp/.X11-unix/X$n ]] && break; sleep 0.1; done
  DISPLAY=":$n" "$@"
  exit $?
done
echo "no free X display number: skipped"
exit 77
