#!/bin/sh
# Loads a page in headless Chromium for the browser tests (tests/browser/report_browser_test.cc):
#   headless.sh dom URL [OUT.png]   the DOM after the page's scripts ran, on stdout (and a
#                                   1000 x 750 screenshot of the same load into OUT.png)
#   headless.sh check               only whether a Chromium is installed
# The page runs for VANTAGE_VIRTUAL_TIME_MS of virtual time (default 4000: timers fire, so a live
# page reloads its data). VANTAGE_CHROMIUM names the browser (default: the first of chromium,
# chromium-browser, google-chrome on the PATH). Exit 77 when there is none (the tests then skip).
set -eu
mode=$1
url=${2:-}
out=${3:-}
browser=${VANTAGE_CHROMIUM:-}
if [ -z "$browser" ]; then
  for b in chromium chromium-browser google-chrome; do
    if command -v "$b" >/dev/null 2>&1; then
      browser=$b
      break
    fi
  done
fi
if [ -z "$browser" ] || ! command -v "$browser" >/dev/null 2>&1; then
  echo "headless.sh: no Chromium found${browser:+ (VANTAGE_CHROMIUM=$browser)} (apt-get install chromium, or make deps)" >&2
  exit 77
fi
case $mode in
  check) exit 0 ;;
  dom) ;;
  *) echo "headless.sh: the mode must be dom or check" >&2; exit 2 ;;
esac
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
set -- --headless --disable-gpu --no-sandbox --no-first-run --disable-dev-shm-usage --hide-scrollbars \
  --user-data-dir="$profile" --virtual-time-budget="${VANTAGE_VIRTUAL_TIME_MS:-4000}" --window-size=1000,750
if [ -n "$out" ]; then
  set -- "$@" --screenshot="$out"
fi
timeout 120 "$browser" "$@" --dump-dom "$url" 2>/dev/null
