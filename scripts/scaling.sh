#!/usr/bin/env bash
# Time against vertex count: EMD (3 IMFs, μ = 0.1) on bunny00 and its
# Loop subdivisions (37,706 / 150,818 / 603,266 vertices) and FPMD (Fig. 14(a) parameters) on
# armadillo and its subdivisions (26,002 / 104,002 / 416,002), per stage, median of 3 runs
# each (bench/table1.cpp). Writes OUT/scaling.tsv and the plot OUT/scaling.png (gnuplot,
# installed from Debian's packages if missing), and prints a Markdown table with the time per
# vertex and its ratio to the smallest mesh of the series.
# Usage: scripts/scaling.sh [OUT]   (default OUT = out/scaling)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/scaling}
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" >/dev/null
command -v gnuplot >/dev/null || {
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends gnuplot-nox >/dev/null; }
bin="$root/build/app/meshemd" t1="$root/build/bench/meshemd_table1" data="$root/data/cgal/meshes"
mkdir -p "$out"
for base in bunny00 armadillo; do
  cp -n "$data/$base.off" "$out/${base}_0.off"
  for t in 1 2; do [ -f "$out/${base}_$t.ply" ] || "$bin" subdivide "$data/$base.off" --times $t -o "$out/${base}_$t.ply" -q; done
done
tsv="$out/scaling.tsv"
printf 'series\tvertices\tsignal_s\tdecomposition_s\treconstruction_s\ttotal_s\tpeak_rss_mb\n' > "$tsv"
run() {  # run SERIES MESH METHOD OPTIONS...
  local js
  js=$("$t1" "$2" "$3" "${@:4}" --repeat 3)
  val() { printf '%s\n' "$js" | sed -n "s/.*\"$1\": \\([-0-9.e+]*\\).*/\\1/p"; }
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$(val vertices)" "$(val signal_s)" "$(val decomposition_s)" \
    "$(val reconstruction_s)" "$(val total_s)" "$(val peak_rss_mb)" >> "$tsv"
}
for f in "$out/bunny00_0.off" "$out/bunny00_1.ply" "$out/bunny00_2.ply"; do run "EMD bunny00" "$f" emd --mu 0.1; done
for f in "$out/armadillo_0.off" "$out/armadillo_1.ply" "$out/armadillo_2.ply"; do
  run "FPMD armadillo" "$f" fpmd --t 0.6 --tau 0.6 --mu 0.1
done
echo "| series | #V | signal s | decomposition s | reconstruction s | total s | µs per vertex (total) | per-vertex ratio to the smallest | peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|---|"
awk -F'\t' 'NR > 1 { pv = 1e6 * $6 / $2; if (!($1 in first)) first[$1] = pv;
  printf "| %s | %d | %.3f | %.2f | %.2f | %.2f | %.1f | %.2f | %s |\n", $1, $2, $3, $4, $5, $6, pv, pv / first[$1], $7 }' "$tsv"
gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output "$out/scaling.png"
set logscale xy
set key top left
set grid
set xlabel "vertices"
set ylabel "wall time (s), median of 3"
set title "meshemd on the 2-core CI machine: time per stage against vertex count"
set datafile separator "\t"
plot "< grep '^EMD' $tsv" using 2:4 with linespoints lw 2 title "EMD decomposition (bunny00 series)", \
     "< grep '^EMD' $tsv" using 2:5 with linespoints lw 2 title "EMD reconstruction", \
     "< grep '^FPMD' $tsv" using 2:4 with linespoints lw 2 title "FPMD decomposition (armadillo series)", \
     "< grep '^FPMD' $tsv" using 2:5 with linespoints lw 2 title "FPMD reconstruction", \
     "< grep '^EMD' $tsv" using 2:3 with linespoints lw 2 title "signal (bunny00 series)", \
     [3e4:7e5] 2e-5*x with lines dt 2 lc rgb "gray" title "linear (slope 1)"
GP
echo
echo "plot: $out/scaling.png"
