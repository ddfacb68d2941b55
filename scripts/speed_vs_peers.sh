#!/usr/bin/env bash
# Denoising speed against the peers: `meshemd denoise` (default
# options) vs MeshDenoiser (meshsdfilter-tools, docs/method.md §10 options) vs `OpenMesh-Smoothing 10`,
# on the same noisy meshes (K = 0.1, seed 1), each program in its own process, interleaved,
# median of 3 wall times (read + write included for every program). Prints a Markdown table
# (about 3 minutes).
# Usage: scripts/speed_vs_peers.sh [OUT]   (default OUT = out/speed)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/speed}
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" >/dev/null
bash "$root/scripts/install_peers.sh"
bin="$root/build/app/meshemd" data="$root/data/cgal/meshes"
mkdir -p "$out"
# CGAL's meshes as they are: MeshDenoiser needs ~25 s at 38k vertices, minutes beyond.
meshes=("$data/fandisk.off" "$data/armadillo.off" "$data/bunny00.off")
now() { date +%s.%N; }
median3() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
echo "| mesh | #V | ours s | MeshDenoiser s | OpenMesh-Smoothing s | MeshDenoiser / ours | OpenMesh-Smoothing / ours |"
echo "|---|---|---|---|---|---|---|"
for m in "${meshes[@]}"; do
  name=$(basename "$m" .off)
  noisy="$out/${name}_noisy.off"
  "$bin" noise "$m" -o "$noisy" --sigma 0.1 --seed 1 -q
  nv=$("$bin" info "$noisy" --json | sed -n 's/.*"vertices": \([0-9]*\).*/\1/p' | head -n 1)
  ours=() msd=() oms=()
  for _ in 1 2 3; do
    t0=$(now); "$bin" denoise "$noisy" -o "$out/${name}_ours.off" -q; t1=$(now); ours+=("$(awk -v a="$t1" -v b="$t0" 'BEGIN { print a - b }')")
    t0=$(now); MeshDenoiser "$root/scripts/meshdenoiser.txt" "$noisy" "$out/${name}_msd.off" >/dev/null 2>&1; t1=$(now)
    msd+=("$(awk -v a="$t1" -v b="$t0" 'BEGIN { print a - b }')")
    t0=$(now); OpenMesh-Smoothing 10 "$noisy" "$out/${name}_oms.off" >/dev/null 2>&1; t1=$(now)
    oms+=("$(awk -v a="$t1" -v b="$t0" 'BEGIN { print a - b }')")
  done
  o=$(median3 "${ours[@]}") d=$(median3 "${msd[@]}") s=$(median3 "${oms[@]}")
  printf '| %s | %s | %.2f | %.2f | %.2f | %.2fx | %.2fx |\n' "$name" "$nv" "$o" "$d" "$s" \
    "$(awk -v a="$d" -v b="$o" 'BEGIN { print a / b }')" "$(awk -v a="$s" -v b="$o" 'BEGIN { print a / b }')"
done
