#!/usr/bin/env bash
# Runs the fsw-bench subcommands and rewrites the table of figures in bench/README.md
# (see scripts/bench_table.py; options: --quick, --build DIR, --out DIR, --only a,b, --no-readme).
set -euo pipefail
exec python3 "$(dirname "$0")/bench_table.py" "$@"
