#!/usr/bin/env bash
# The paper's Table 1 rows run by two or more builds side by side, interleaved row by row and
# round by round, so that the machine's load falls on each build alike (docs/performance.md,
# "Before and after"). Each named program is a meshemd_table1 (or meshemd_table1_library);
# prints one Markdown table of decomposition / reconstruction / total seconds (medians over
# rounds of the per-run medians of 3), and the ratio of each build's total to the first's.
# Usage: scripts/table1_ab.sh OUT ROUNDS NAME=PROGRAM [NAME=PROGRAM ...]
#   OUT: a folder with the meshes that scripts/table1.sh prepares (it prepares them if missing).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$1 rounds=$2
shift 2
names=() progs=()
for a in "$@"; do names+=("${a%%=*}"); progs+=("${a#*=}"); done
bin="$root/build/app/meshemd" data="$root/data/cgal/meshes"
mkdir -p "$out"
prep() { [ -f "$out/$1.ply" ] || "$bin" "${@:2}" -o "$out/$1.ply" -q; }
prep lion_30k subdivide "$data/lion.off" --times 1
prep octahedron_4k generate octahedron --subdivide 5
cp -n "$data/fandisk.off" "$out/fandisk.off"
prep nefertiti_4k subdivide "$data/nefertiti.off" --times 2
cp -n "$data/mannequin-devil.off" "$out/mannequin-devil.off"
prep bunny_150k subdivide "$data/bunny00.off" --times 1
prep cube_6k subdivide "$data/cube.off" --scheme midpoint --times 5
prep armadillo_416k subdivide "$data/armadillo.off" --times 2
prep mannequin_52k subdivide "$data/mannequin-devil.off" --times 1
rows=(
  "lion_30k.ply|emd|--mu 0.1"
  "octahedron_4k.ply|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1"
  "fandisk.off|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1"
  "nefertiti_4k.ply|emd|--mu 0.1 --nu 1.0"
  "mannequin-devil.off|emd|--mu 0.1"
  "bunny_150k.ply|emd|--mu 0.1"
  "cube_6k.ply|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1"
  "armadillo_416k.ply|fpmd|--t 0.6 --tau 0.6 --mu 0.1"
  "mannequin_52k.ply|fpmd|--t 0.6 --tau 0.6 --mu 0.1 --nu 1.0"
)
log="$out/ab.jsonl"
: > "$log"
for ((r = 1; r <= rounds; ++r)); do
  for row in "${rows[@]}"; do
    IFS='|' read -r mesh method opts <<< "$row"
    for k in "${!progs[@]}"; do
      # shellcheck disable=SC2086
      js=$("${progs[$k]}" "$out/$mesh" "$method" $opts --repeat 3)
      printf '{"build": "%s", "round": %d, %s\n' "${names[$k]}" "$r" "${js#\{}" >> "$log"
    done
  done
done
/usr/bin/python3 - "$log" "${names[@]}" <<'PY'
import json, statistics, sys
log, names = sys.argv[1], sys.argv[2:]
rows = {}
for line in open(log):
    j = json.loads(line)
    key = (j["mesh"].rsplit("/", 1)[-1], j["method"])
    rows.setdefault(key, {}).setdefault(j["build"], []).append(j)
head = "| mesh | method | " + " | ".join(f"{n} dec / SR / total s" for n in names) + " | " + \
    " | ".join(f"{n} / {names[0]}" for n in names[1:]) + " |"
print(head)
print("|" + "---|" * (2 + len(names) + len(names) - 1))
for (mesh, method), by in rows.items():
    med = {n: {f: statistics.median(x[f] for x in by[n]) for f in ("decomposition_s", "reconstruction_s", "total_s")}
           for n in names}
    cells = [f"{med[n]['decomposition_s']:.3f} / {med[n]['reconstruction_s']:.3f} / {med[n]['total_s']:.3f}" for n in names]
    ratios = [f"{med[n]['total_s'] / med[names[0]]['total_s']:.3f}" for n in names[1:]]
    print(f"| {mesh} | {method} | " + " | ".join(cells) + " | " + " | ".join(ratios) + " |")
PY
