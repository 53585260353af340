#!/usr/bin/env python3
"""Runs the fsw-bench subcommands with --json into out/bench/ and rewrites the table of
figures in bench/README.md (between <!-- bench-table:begin --> and <!-- bench-table:end -->)
with the date, the machine (nproc, CPU model, load average at start) and the git revision.

  python3 scripts/bench_table.py [--quick] [--build DIR] [--only a,b] [--no-readme]

Subcommands missing from `fsw-bench --help` are skipped with a note; a bench that fails
(non-zero exit, no JSON) stops the script with its output's tail and exit status 1, and the
README is left as it was.
"""
import argparse
import datetime
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN, END = "<!-- bench-table:begin -->", "<!-- bench-table:end -->"


def fmt(v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, int):
        return str(v)
    if v == 0:
        return "0"
    if 1000 <= abs(v) < 1e7:
        return f"{v:.0f}"
    return f"{v:.4g}" if abs(v) >= 1e-3 else f"{v:.3e}"


# ---- what each known bench contributes: rows (setup, figure, value, unit) ----

def threads(n):
    return f"{n} thread" + ("s" if n != 1 else "")


def rows_classic(j):
    s = f"{j['volume']} {'x'.join(map(str, j['dims']))}, {j['size']}^2, {threads(j['threads'])}"
    return [(s, "median frame", j["median_ms"], "ms"), (s, "mean frame", j["mean_ms"], "ms")]


def rows_spectral(j):
    out = []
    for r in j["rows"]:
        if "gflop_per_s" not in r:
            continue
        dims = "x".join(map(str, r["dims"])) if isinstance(r["dims"], list) else str(r["dims"])
        out.append((f"{r['backend']}, {dims} {r.get('layout', '')}, {threads(r['threads'])}",
                    f"{r['op']}", r["median_ms"], "ms"))
    return out[:12]


def rows_fourier(j):
    s = f"{j['description']}, {j['backend']}, {threads(j['threads'])}"
    return [(s, "frame", j["frame_s"], "s"),
            (s, "first frame (preprocessing, plans)", j["first_frame_s"], "s"),
            (s, "bare-FFT bound", j["fft_bound_s"], "s"),
            (s, "frame / FFT bound", j["ratio"], "x"),
            (s, "peak RSS", j["peak_rss_mb"], "MiB")]


def rows_preintegrated(j):
    out = []
    for r in j["rows"]:
        if r["variant"] in ("standard", "PI-NN-OC-SB", "PI-BL-OC-SB"):
            s = f"{r['dataset']}, {r['variant']}, {j['backend']}, {threads(j['threads'])}"
            out.append((s, "mean frame", r["mean_ms"], "ms"))
            if r["variant"] != "standard":
                out.append((s, "PI / standard", r["ratio_mean"], "x"))
    return out


def rows_filter_error(j):
    out = []
    methods = [m for m in j["methods"] if m != "fd"]
    rs = j["rows"]
    # zoom: the smallest and largest zoom; shift: the half-sample shift (the worst case)
    for r in (rs[0], rs[-1]) if "zoom" in rs[0] else (rs[len(rs) // 2],):
        key = "zoom" if "zoom" in r else next(k for k in r if k not in ("rms", "image_length"))
        best = min(methods, key=lambda m: r["rms"][m])
        s = f"ML-extended z = 0 slice, {key} {fmt(r[key])}"
        out.append((s, "RMS, FD (Fourier)", r["rms"]["fd"], ""))
        out.append((s, f"RMS, best filter ({best})", r["rms"][best], ""))
    out.append(("all rows", "rows where FD is not the lowest", j["rows_where_fd_is_not_lowest"], ""))
    return out


def rows_threads(j):
    out = []
    for r in j["rows"]:
        setup = j["fourier_setup"] if r["renderer"] == "fourier" else j["classic_setup"]
        s = f"{r['renderer']}: {setup}, {threads(r['threads'])} (ran on {r['effective_threads']})"
        out.append((s, "median frame", r["median_ms"], "ms"))
        if r["threads"] > 1:
            out.append((s, "speed-up vs 1 thread", r["speedup"], "x"))
    return out


def rows_backends(j):
    d = j["device"]
    out = [(f"CPU {threads(j['cpu_threads'])} vs OpenCL {d['platform']}", "OpenCL device",
            f"{d['name']} ({d['type']})", "")]
    for r in j["rows"]:
        s = f"{r['pipeline']}: {r['setup']}"
        unit = "ms"
        out.append((s, "CPU", r["cpu_ms"], unit))
        out.append((s, "OpenCL", r["opencl_ms"], unit))
        out.append((s, "CPU / OpenCL", r["ratio"], "x"))
        out.append((s, "OpenCL first (cold)", r["opencl_first_ms"], unit))
        out.append((s, "max abs difference", r["max_abs_diff"], ""))
        if "opencl_frame_over_fft" in r:
            out.append((s, "OpenCL inverse FFTs (clFFT)", r["opencl_fft_ms"], unit))
            out.append((s, "OpenCL frame / its FFT time", r["opencl_frame_over_fft"], "x"))
    return out


def rows_volpack(j):
    out = []
    for r in j["rows"]:
        s = f"{r['dataset']}, {r['renderer']}, {threads(r['threads'])}, {j['size']}^2"
        out.append((s, "median frame", r["median_ms"], "ms"))
        if r["renderer"] != "volpack":
            out.append((s, "/ VolPack (median)", r["ratio_median"], "x"))
        elif len(r.get("by_cpu", [])) > 1:
            # How unequal the CPUs were: fsw's threads run on all of them (bench/README.md).
            times = [c["median_ms"] for c in r["by_cpu"]]
            out.append((s, "slowest CPU / fastest (VolPack)", max(times) / min(times), "x"))
    return out


def rows_gradient_error(j):
    out = []
    for r in j["rows"]:
        s = f"{r['field']}, iso {j['iso']}, step {j['step']}, zoom {j['zoom']}, {r['label']}"
        out.append((s, "mean angular error", r["mean_deg"], "deg"))
        out.append((s, "95th percentile angular error", r["p95_deg"], "deg"))
    return out


def rows_fd_vs_spatial(j):
    out = []
    for r in j["rows"]:
        s = f"{j['setup']}, {r['label']}, {threads(j['threads'])}"
        out.append((s, "median frame", r["frame_ms"], "ms"))
    out.append((j["setup"], "FD / DO C3 4EF (goal <= 0.5)", j["fd_over_do_c3_4ef"], "x"))
    return out


def rows_images(j):
    return [(f"{r['volume']}, {r['method']}, {j['size']}^2 (reference: {r['reference']})",
             "rmse against the reference", r["rmse_vs_reference"], "") for r in j["rows"]]


# name: (full arguments, quick arguments, extractor); JSON goes to out/bench/NAME.json
BENCHES = [
    ("classic", [], ["--frames", "20"], rows_classic),
    ("spectral", [], ["--reps", "5"], rows_spectral),
    ("fourier-standard", [], ["--frames", "1"], rows_fourier),
    ("fourier-volume", ["{data}/engine.nii.gz"], ["{data}/engine.nii.gz"], rows_fourier),
    ("preintegrated", [], ["--dataset", "brainsmall", "--frames", "10"], rows_preintegrated),
    ("zoom-error", [], [], rows_filter_error),
    ("shift-error", [], [], rows_filter_error),
    ("threads", ["--max", "{nproc_plus_1}", "--plot", "{out}/threads.png"],
     ["--frames", "1", "--classic-frames", "5", "--plot", "{out}/threads.png"], rows_threads),
    ("backends", [], ["--quick"], rows_backends),
    ("volpack", [], ["--dataset", "brainsmall", "--frames", "10"], rows_volpack),
    ("gradient-error", [], ["--fields", "ml-extended", "--step", "0.1"], rows_gradient_error),
    ("images", [], [], rows_images),
    ("fd-vs-spatial", [], ["--frames", "1"], rows_fd_vs_spatial),
]


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def machine():
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    with open("/proc/loadavg") as f:
        load = " ".join(f.read().split()[:3])
    rev = sh(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).stdout.strip() or "unknown"
    if sh(["git", "-C", ROOT, "diff", "--quiet", "HEAD"]).returncode != 0:
        rev += " (with uncommitted changes)"
    return {"nproc": os.cpu_count(), "cpu": model, "load": load, "rev": rev}


def subcommands(bench):
    out = sh([bench, "--help"])
    if out.returncode != 0:
        sys.exit(f"bench-table: {bench} --help failed:\n{out.stderr}")
    names, inside = [], False
    for line in out.stdout.splitlines():
        if line.startswith("Subcommands:"):
            inside = True
        elif inside and re.match(r"^  \S", line):
            names.append(line.split()[0])
    return names


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer frames and smaller setups")
    ap.add_argument("--build", default="build", help="build directory holding fsw-bench")
    ap.add_argument("--out", default="out/bench", help="where the JSON and logs go")
    ap.add_argument("--only", default="", help="comma-separated subcommands (default: all)")
    ap.add_argument("--no-readme", action="store_true", help="print the table, keep README")
    args = ap.parse_args()
    os.chdir(ROOT)
    bench = os.path.join(args.build, "fsw-bench")
    if not os.access(bench, os.X_OK):
        sys.exit(f"bench-table: no {bench} (build first, or pass --build DIR)")
    os.makedirs(args.out, exist_ok=True)
    info = machine()
    start = datetime.datetime.now().astimezone()
    print(f"bench-table: {info['nproc']} CPUs ({info['cpu']}), load {info['load']}, "
          f"rev {info['rev']}", flush=True)
    have = subcommands(bench)
    only = [s for s in args.only.split(",") if s]
    subst = {"out": args.out, "data": os.path.join("..", "shared", "data"),
             "nproc_plus_1": str((os.cpu_count() or 1) + 1)}
    table, notes = [], []
    for name, full, quick, extract in BENCHES:
        if only and name not in only:
            continue
        if name not in have:
            notes.append(f"`{name}`: not in `fsw-bench --help` of this build, skipped")
            print(f"bench-table: {name}: not a subcommand of this fsw-bench, skipped", flush=True)
            continue
        extra = [a.format(**subst) for a in (quick if args.quick else full)]
        missing = [a for a in extra if a.endswith((".nii.gz", ".raw", ".nrrd")) and
                   not os.path.exists(a)]
        if missing:
            notes.append(f"`{name}`: {missing[0]} not found, skipped")
            continue
        takes_json = "--json" in sh([bench, name, "--help"]).stdout
        jpath = os.path.join(args.out, name + ".json")
        if os.path.exists(jpath):
            os.remove(jpath)
        cmd = [bench, name] + extra + (["--json", jpath] if takes_json else [])
        print(f"bench-table: {' '.join(cmd)}", flush=True)
        with open("/proc/loadavg") as f:
            load = f.read().split()[0]
        t0 = time.time()
        r = sh(cmd)
        wall = time.time() - t0
        with open(os.path.join(args.out, name + ".log"), "w") as f:
            f.write(f"$ {' '.join(cmd)}\n{r.stdout}\n--- stderr ---\n{r.stderr}")
        if r.returncode != 0 or (takes_json and not os.path.exists(jpath)):
            tail = "\n".join((r.stdout + r.stderr).splitlines()[-25:])
            print(f"bench-table: FAILED: {' '.join(cmd)} (exit status {r.returncode})\n{tail}",
                  file=sys.stderr)
            sys.exit(1)
        rows = []
        if takes_json:
            with open(jpath) as f:
                rows = extract(json.load(f))
        rows.append((f"whole run (load average {load} at its start)", "wall time", wall, "s"))
        table += [(name,) + row for row in rows]
        print(f"bench-table: {name}: {wall:.1f} s", flush=True)
    with open("/proc/loadavg") as f:
        load_end = " ".join(f.read().split()[:3])

    mode = "--quick" if args.quick else "full"
    lines = [
        f"Generated by `scripts/bench-table.sh{' --quick' if args.quick else ''}` on "
        f"{start.strftime('%Y-%m-%d %H:%M %Z')} ({mode} run): {info['nproc']} CPUs "
        f"({info['cpu']}), load average {info['load']} at start and {load_end} at the end "
        f"(1, 5, 15 min), git revision {info['rev']}. JSON and logs in `{args.out}/`.",
        "",
        "| benchmark | setup | figure | value | unit |",
        "|---|---|---|---|---|",
    ]
    for name, setup, figure, value, unit in table:
        lines.append(f"| {name} | {setup} | {figure} | {fmt(value)} | {unit} |")
    if notes:
        lines += [""] + [f"- {n}" for n in notes]
    text = "\n".join(lines)
    if args.no_readme:
        print(text)
        return
    readme = os.path.join("bench", "README.md")
    with open(readme) as f:
        old = f.read()
    if BEGIN not in old or END not in old:
        sys.exit(f"bench-table: {readme} lacks the markers {BEGIN} ... {END}")
    head, rest = old.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(readme, "w") as f:
        f.write(head + BEGIN + "\n" + text + "\n" + END + tail)
    print(f"bench-table: wrote the table ({len(table)} rows) into {readme}")


if __name__ == "__main__":
    main()
