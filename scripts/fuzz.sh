#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang-14) in build-fuzz/ and runs each for
# SECONDS (default 60) on its corpus: a copy of tests/fuzz/corpus/<harness> in
# build-fuzz/corpus/<harness> (kept between runs, so it grows; the repository's seeds are never
# written), with the inputs of tests/fuzz/regressions/<harness> replayed first.
#   bash scripts/fuzz.sh [--only a,b] [SECONDS]
# Fails (exit 1) on any crash, sanitizer report, leak, input slower than 5 s or over 2 GiB; the
# failing input is in build-fuzz/artifacts/<harness>/. Prints a line per harness (executions,
# executions per second, coverage: libFuzzer's cov and ft, corpus size) and writes them to
# build-fuzz/fuzz-summary.json. FSW_FUZZ_JOBS harnesses run at a time (default: the CPUs, at
# most 2); --only dicom,tiff (or FSW_FUZZ_HARNESSES="nrrd den") runs some only.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() {
  echo "usage: bash scripts/fuzz.sh [--only HARNESS,...] [SECONDS]  (SECONDS: a whole number" \
       ">= 1)" >&2
  exit 2
}
only=""
seconds=""
while [ $# -gt 0 ]; do
  case "$1" in
    --only) [ $# -ge 2 ] || usage; only="$2"; shift 2 ;;
    --only=*) only="${1#--only=}"; shift ;;
    *) [ -z "$seconds" ] || usage; seconds="$1"; shift ;;
  esac
done
seconds="${seconds:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then usage; fi
harnesses=(raw nrrd nrrd_detached nifti nifti_gz metaimage metaimage_detached den dicom tiff
           tf_json cli_options viewer_message volume_box)
all=" ${harnesses[*]} "
if [ -n "$only" ]; then
  IFS=, read -r -a harnesses <<<"$only"
elif [ -n "${FSW_FUZZ_HARNESSES:-}" ]; then
  read -r -a harnesses <<<"$FSW_FUZZ_HARNESSES"
fi
for h in "${harnesses[@]}"; do
  if [[ "$all" != *" $h "* ]]; then
    echo "fuzz: no harness '$h' (expected some of:$all)" >&2
    exit 2
  fi
done
declare -A dict=([nrrd]=nrrd [nrrd_detached]=nrrd [metaimage]=metaimage
                 [metaimage_detached]=metaimage [dicom]=dicom [tf_json]=tf_json
                 [cli_options]=cli [viewer_message]=viewer_message)
start=$(date +%s)
bash "$root/scripts/install-deps.sh"

build="$root/build-fuzz"
generator=()
if command -v ninja >/dev/null; then generator=(-G Ninja); fi
if [ -f "$build/CMakeCache.txt" ] && ! grep -q "^CMAKE_GENERATOR:INTERNAL=${generator[1]:-Unix Makefiles}$" "$build/CMakeCache.txt"; then
  generator=()  # an existing build folder keeps its generator
fi
cmake -S "$root/tests/fuzz" -B "$build" "${generator[@]}" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
built=$(date +%s)

jobs="${FSW_FUZZ_JOBS:-$(nproc)}"
if [ -z "${FSW_FUZZ_JOBS:-}" ] && [ "$jobs" -gt 2 ]; then jobs=2; fi

# Third-party leaks outside fsw's control (the OpenCL stack) are suppressed as in the
# sanitizer test run; everything else that leaks fails.
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
unset FSW_BACKEND FSW_DEVICE

run_one() {
  local h="$1" corpus="$build/corpus/$1" artifacts="$build/artifacts/$1/" log="$build/logs/$1.log"
  rm -rf "$artifacts"  # what this run finds
  mkdir -p "$corpus" "$artifacts" "$build/logs"
  cp -n "$root/tests/fuzz/corpus/$h"/* "$corpus"/ 2>/dev/null || true
  local extra=()
  if [ -n "${dict[$h]:-}" ]; then extra+=("-dict=$root/tests/fuzz/dict/${dict[$h]}.dict"); fi
  local dirs=("$corpus")
  if [ -d "$root/tests/fuzz/regressions/$h" ]; then dirs+=("$root/tests/fuzz/regressions/$h"); fi
  local rc=0
  (cd "$build/logs" && "$build/fuzz_$h" -max_total_time="$seconds" -timeout=5 \
     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts" "${extra[@]}" \
     "${dirs[@]}" </dev/null >"$log" 2>&1) || rc=$?
  echo "$rc" >"$build/logs/$h.rc"
}

rm -f "$build"/logs/*.rc
running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
done
wait
done_at=$(date +%s)

/usr/bin/python3 - "$build" "$seconds" "$((built - start))" "$((done_at - built))" \
  "$((done_at - start))" "${harnesses[@]}" <<'PY'
import json, os, re, sys
build, seconds, build_s, run_s, total_s = sys.argv[1], int(sys.argv[2]), *map(int, sys.argv[3:6])
harnesses = sys.argv[6:]
rows, failed = [], []
print("%-20s %12s %9s %7s %8s %8s  %s" % ("harness", "execs", "exec/s", "cov", "ft", "corpus",
                                         "result"))
for h in harnesses:
    log = open(os.path.join(build, "logs", h + ".log"), errors="replace").read()
    rc = int(open(os.path.join(build, "logs", h + ".rc")).read())
    stat = dict(re.findall(r"^stat::(\w+):\s*(\d+)", log, re.M))
    cov = re.findall(r"^#\d+\s+\w+\s+cov: (\d+) ft: (\d+)", log, re.M)
    corpus_dir = os.path.join(build, "corpus", h)
    artifacts = sorted(os.path.join(build, "artifacts", h, f)
                       for f in os.listdir(os.path.join(build, "artifacts", h)))
    reason = ""
    if rc != 0:
        m = re.search(r"==\d+==\s*(ERROR: .*|WARNING: .*)|(SUMMARY: .*)|(ALARM: .*)|"
                      r"(libFuzzer: .*)|(runtime error: .*)", log)
        reason = next((g for g in m.groups() if g), "").strip() if m else "exit %d" % rc
    row = {
        "harness": h, "seconds": seconds, "exit_code": rc, "ok": rc == 0,
        "execs": int(stat.get("number_of_executed_units", 0)),
        "execs_per_second": int(stat.get("average_exec_per_sec", 0)),
        "cov": int(cov[-1][0]) if cov else 0, "ft": int(cov[-1][1]) if cov else 0,
        "new_units": int(stat.get("new_units_added", 0)),
        "corpus_size": len(os.listdir(corpus_dir)),
        "peak_rss_mb": int(stat.get("peak_rss_mb", 0)),
        "slowest_unit_seconds": int(stat.get("slowest_unit_time_sec", 0)),
        "failure": reason, "artifacts": [a for a in artifacts if os.path.isfile(a)],
        "log": os.path.join(build, "logs", h + ".log"),
    }
    rows.append(row)
    result = "ok" if rc == 0 else "FAILED: " + reason
    print("%-20s %12d %9d %7d %8d %8s  %s" % (h, row["execs"], row["execs_per_second"], row["cov"],
                                            row["ft"], "%d(+%d)" % (row["corpus_size"],
                                                                   row["new_units"]), result))
    if rc != 0:
        failed.append(h)
        for a in row["artifacts"]:
            print("    input: " + a)
        print("    log:   " + row["log"])
summary = {"seconds_per_harness": seconds, "build_seconds": build_s, "run_seconds": run_s,
           "total_seconds": total_s, "total_execs": sum(r["execs"] for r in rows),
           "failed": failed, "harnesses": rows}
with open(os.path.join(build, "fuzz-summary.json"), "w") as f:
    json.dump(summary, f, indent=2)
print("fuzz: %d harnesses x %d s, %d execs; build %d s, runs %d s, total %d s; %s"
      % (len(rows), seconds, summary["total_execs"], build_s, run_s, total_s,
         "FAILED: " + " ".join(failed) if failed else "no crash, leak, timeout or OOM"))
print("fuzz: summary in " + os.path.join(build, "fuzz-summary.json"))
sys.exit(1 if failed else 0)
PY
