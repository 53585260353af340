#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what fsw needs, builds it, and renders
# an image (the built-in Marschner-Lobb volume unless a volume file is given).
#   bash scripts/demo.sh [VOLUME [more fsw render options]]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j"$(nproc)" --target fsw-cli
mkdir -p "$root/out"
"$root/build/fsw" render "$@" --shading -o "$root/out/fsw-demo.png"
