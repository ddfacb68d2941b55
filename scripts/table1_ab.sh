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
source "$root/scripts/table1_rows.sh"  # prepares the meshes; rows: fig|mesh|method|options|paper...
log="$out/ab.jsonl"
: > "$log"
for ((r = 1; r <= rounds; ++r)); do
  for row in "${rows[@]}"; do
    IFS='|' read -r _ mesh method opts _ <<< "$row"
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
