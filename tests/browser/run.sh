#!/usr/bin/env bash
# The browser test of `fsw view`: starts the server, drives the page in chromium
# (puppeteer-core, no browser download) and writes screenshots and measurements.
#
#   tests/browser/run.sh FSW_BINARY OUT_DIR [VOLUME]
#
# Environment (all optional):
#   FSW_FAST=classic|preintegrated   the fast method (default classic)
#   FSW_SIZE=512 or 640x480          the canvas size in device pixels (default 512x512)
#   FSW_VIEW_ARGS="--web-dir web"    more arguments for `fsw view`
#   FSW_CHROMIUM=/usr/bin/chromium   the browser
#   FSW_HEADFUL=1                    show the browser window
# Exit status: 0 when every check passed; 77 when node or the browser is missing.
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 FSW_BINARY OUT_DIR [VOLUME]" >&2
  exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
fsw="$(realpath "$1")"
out="$2"
volume="${3:-}"
mkdir -p "$out"
out="$(realpath "$out")"

if [[ ! -x "$fsw" ]]; then
  echo "run.sh: $fsw is not an executable" >&2
  exit 2
fi
# Exit 77 (ctest's SKIP_RETURN_CODE) when the machine has no node or no browser.
command -v node >/dev/null || { echo "run.sh: node is not installed: skipped" >&2; exit 77; }
chromium="${FSW_CHROMIUM:-/usr/bin/chromium}"
[[ -x "$chromium" ]] || { echo "run.sh: no browser at $chromium: skipped" >&2; exit 77; }

# Dependencies: once, and again when the lock file changed.
if [[ ! -d "$here/node_modules" || "$here/package-lock.json" -nt "$here/node_modules" ]]; then
  (cd "$here" && npm ci --no-audit --no-fund)
  touch "$here/node_modules"
fi

server_log="$out/server.log"
args=(view)
[[ -n "$volume" ]] && args+=("$volume")
args+=(--port 0)
# shellcheck disable=SC2206
[[ -n "${FSW_VIEW_ARGS:-}" ]] && args+=(${FSW_VIEW_ARGS})

"$fsw" "${args[@]}" >"$server_log" 2>&1 &
server_pid=$!
cleanup() {
  if kill -0 "$server_pid" 2>/dev/null; then
    kill "$server_pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$server_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$server_pid" 2>/dev/null || true
  fi
  wait "$server_pid" 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The server prints one line `fsw view: http://127.0.0.1:PORT/?token=TOKEN`.
url=""
for _ in $(seq 600); do
  url="$(grep -o 'http://127\.0\.0\.1:[0-9]*/?token=[0-9A-Za-z]*' "$server_log" | head -n 1 || true)"
  [[ -n "$url" ]] && break
  if ! kill -0 "$server_pid" 2>/dev/null; then
    echo "run.sh: the server exited before printing its URL:" >&2
    cat "$server_log" >&2
    exit 1
  fi
  sleep 0.1
done
if [[ -z "$url" ]]; then
  echo "run.sh: no URL from the server within 60 s:" >&2
  cat "$server_log" >&2
  exit 1
fi
echo "run.sh: server at ${url%%\?*} (pid $server_pid)"

status=0
FSW_URL="$url" FSW_OUT_DIR="$out" FSW_VOLUME="$volume" node "$here/viewer.test.mjs" || status=$?
if ! kill -0 "$server_pid" 2>/dev/null; then
  echo "run.sh: the server died during the test; its log:" >&2
  cat "$server_log" >&2
  status=1
fi
exit "$status"
