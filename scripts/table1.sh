#!/usr/bin/env bash
# The paper's Table 1 reproduced on this machine (docs/performance.md). Prepares the meshes
# (CGAL's, subdivided to the paper's vertex counts), runs each row in its own process
# (median of 3 runs, peak RSS of the row), prints a Markdown table with the paper's timings
# (MATLAB 2012 on an i5-3230 laptop: another machine) beside ours.
# Usage: scripts/table1.sh [OUT]   (default OUT = out/table1)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/table1}
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" >/dev/null
bin="$root/build/app/meshemd" t1="$root/build/bench/meshemd_table1" data="$root/data/cgal/meshes"
mkdir -p "$out"
source "$root/scripts/table1_rows.sh"
echo "| Fig. | mesh (ours) | #V ours / paper | method | decomposition s (paper) | SR s (paper) | total s (paper) | speed-up total | peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|---|"
for row in "${rows[@]}"; do
  IFS='|' read -r fig mesh method opts pv pemd pfpmd psr ptot <<< "$row"
  # shellcheck disable=SC2086
  js=$("$t1" "$out/$mesh" "$method" $opts --repeat 3)
  val() { printf '%s\n' "$js" | sed -n "s/.*\"$1\": \\([-0-9.e+]*\\).*/\\1/p"; }
  dec=$(val decomposition_s) rec=$(val reconstruction_s) tot=$(val total_s) v=$(val vertices) rss=$(val peak_rss_mb)
  pdec=${pemd:-$pfpmd}
  printf '| %s | %s | %s / %s | %s | %.2f (%s) | %.2f (%s) | %.2f (%s) | %.2fx | %s |\n' "$fig" "$mesh" "$v" "$pv" "$method" \
    "$dec" "$pdec" "$rec" "$psr" "$tot" "$ptot" "$(awk -v a="$ptot" -v b="$tot" 'BEGIN { print a / b }')" "$rss"
  [ "$mesh" = armadillo_416k.ply ] && a_v=$v a_dec=$dec a_rec=$rec
done

# Fig. 14(a) at the paper's 501,500 vertices: no CGAL mesh Loop-subdivides to that count, so
# FPMD with the row's parameters runs on meshes on either side (lion Loop x3, an open mesh
# whose reconstruction pays for its long boundary; bunny00 Loop x2) and the decomposition and
# reconstruction are interpolated linearly in the vertex count between armadillo-416k (above)
# and bunny-603k.
echo
echo "| mesh (ours) | #V | decomposition s | SR s | total s | peak RSS MB |"
echo "|---|---|---|---|---|---|"
for mesh in lion_476k.ply bunny_603k.ply; do
  js=$("$t1" "$out/$mesh" fpmd --t 0.6 --tau 0.6 --mu 0.1 --repeat 3)
  val() { printf '%s\n' "$js" | sed -n "s/.*\"$1\": \\([-0-9.e+]*\\).*/\\1/p"; }
  printf '| %s | %s | %.2f | %.2f | %.2f | %s |\n' "$mesh" "$(val vertices)" "$(val decomposition_s)" \
    "$(val reconstruction_s)" "$(val total_s)" "$(val peak_rss_mb)"
  [ "$mesh" = bunny_603k.ply ] && b_v=$(val vertices) b_dec=$(val decomposition_s) b_rec=$(val reconstruction_s)
done
awk -v av="$a_v" -v ad="$a_dec" -v ar="$a_rec" -v bv="$b_v" -v bd="$b_dec" -v br="$b_rec" 'BEGIN {
  w = (501500 - av) / (bv - av)
  printf "| interpolated (armadillo-416k, bunny-603k) | 501500 | %.2f (paper 36.82) | %.2f (paper 10.41) | | |\n", ad + w * (bd - ad), ar + w * (br - ar) }'

# Side-by-side ratios, measured in this run (each mode in its own process, median of 3):
# optimised (library defaults) vs serial envelopes vs naive (every envelope system analysed
# and factorised from scratch, one thread), and the floor: one analysis + factorisation + solve
# of the first envelope system.
ratio_rows=(
  "lion_30k.ply|emd|--mu 0.1"
  "fandisk.off|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1"
  "mannequin_52k.ply|fpmd|--t 0.6 --tau 0.6 --mu 0.1 --nu 1.0"
  "bunny_150k.ply|emd|--mu 0.1"
)
echo
echo "| mesh | method | naive s | serial s | optimised s | floor s | naive / optimised | optimised / floor |"
echo "|---|---|---|---|---|---|---|---|"
for row in "${ratio_rows[@]}"; do
  IFS='|' read -r mesh method opts <<< "$row"
  declare -A dec=()
  fl=""
  for mode in naive serial optimised; do
    # shellcheck disable=SC2086
    js=$("$t1" "$out/$mesh" "$method" $opts --repeat 3 --mode $mode)
    dec[$mode]=$(printf '%s\n' "$js" | sed -n 's/.*"decomposition_s": \([-0-9.e+]*\).*/\1/p')
    [ "$mode" = optimised ] && fl=$(printf '%s\n' "$js" | sed -n 's/.*"floor_s": \([-0-9.e+]*\).*/\1/p')
  done
  printf '| %s | %s | %.2f | %.2f | %.2f | %.2f | %.1fx | %.1fx |\n' "$mesh" "$method" "${dec[naive]}" "${dec[serial]}" \
    "${dec[optimised]}" "$fl" "$(awk -v a="${dec[naive]}" -v b="${dec[optimised]}" 'BEGIN { print a / b }')" \
    "$(awk -v a="${dec[optimised]}" -v b="$fl" 'BEGIN { print a / b }')"
  unset dec
done
