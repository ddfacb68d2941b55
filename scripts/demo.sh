#!/usr/bin/env bash
# README command 1: install what is missing, build, run the main job on fandisk -> out/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
bash "$root/scripts/main_job.sh" "$root/build/app/meshemd" "$root/data/cgal/meshes" "$root/out"
