#!/usr/bin/env bash
# The viewer's benchmark rows: for each volume and fast method, the browser test
# (tests/browser/run.sh: fsw view driven by headless Chromium) measures painted frames per
# second during a scripted drag and the input-event-to-painted-frame latency (median, p95).
#   bash scripts/bench-viewer.sh [--build DIR] [--out DIR]
# Writes OUT/viewer.json (default out/bench/) and prints a CSV row per run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
out="$root/out/bench"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "usage: $0 [--build DIR] [--out DIR]" >&2; exit 2 ;;
  esac
done
volumes=(/usr/share/doc/libvolpack1-dev/examples/brainsmall.den "$root/../shared/data/engine.nii.gz")
mkdir -p "$out/viewer"
runs=()
for volume in "${volumes[@]}"; do
  [ -f "$volume" ] || { echo "bench-viewer: $volume missing, skipped" >&2; continue; }
  for fast in classic preintegrated; do
    dir="$out/viewer/$(basename "$volume" | cut -d. -f1)-$fast"
    FSW_FAST="$fast" bash "$root/tests/browser/run.sh" "$build/fsw" "$dir" "$volume" \
      >"$dir.log" 2>&1 || { echo "bench-viewer: run failed, see $dir.log" >&2; exit 1; }
    runs+=("$dir/viewer-measurements.json")
  done
done
/usr/bin/python3 - "$out/viewer.json" "${runs[@]}" <<'PY'
import json, sys, os
rows = [json.load(open(p)) for p in sys.argv[2:]]
json.dump({"machine": {"nproc": os.cpu_count(), "load": os.getloadavg()}, "runs": rows},
          open(sys.argv[1], "w"), indent=2)
print("volume,fast,size,fps,latency_median_ms,latency_p95_ms,cancel_ms")
for r in rows:
    print(",".join(str(r.get(k, "")) for k in
                   ("volume", "fast", "size", "fps", "latencyMedianMs", "latencyP95Ms", "cancelMs")))
PY
