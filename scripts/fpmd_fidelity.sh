#!/usr/bin/env bash
# FPMD's fidelity at the paper's settings of Fig. 4 and 5 (docs/fpmd.md): the octahedron with
# 4,098 vertices and fandisk, Gaussian noise of K = 0.05 mean edge lengths, seeds 1-3; FPMD with
# t 0.8, τ 0.3, λ 0.1, 3 levels and the detected features; the third residue rebuilt with Eq. 16
# (target paper). Each row is one reading of Eq. 12-15 (docs/fpmd.md) or one μ; the columns are
# means over the seeds of Ea (degrees), Ev (x 1e4), the turn of the face normals across the clean
# mesh's sharp edges (clean: 70.53 and 86.75 degrees), and at its corners (on >= 3 sharp edges)
# the distance to the clean corner (mean edge lengths) and the angle defect (clean: 120 and 32.1
# degrees). Prints a Markdown table and writes OUT/fpmd_fidelity.csv.
# Usage: bash scripts/fpmd_fidelity.sh OUT   (about 2 minutes)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: fpmd_fidelity.sh OUT}
M=$root/build/app/meshemd
[ -x "$M" ] || bash "$root/scripts/build.sh"
mkdir -p "$out/work"
w=$out/work
"$M" generate octahedron --subdivide 5 -o "$w/octahedron.off" -q
cp "$root/data/cgal/meshes/fandisk.off" "$w/fandisk.off"
models="octahedron fandisk"
seeds="1 2 3"
for m in $models; do
  "$M" signal "$w/$m.off" -o "$w/${m}_clean_signal.ply" -q
  "$M" features "$w/$m.off" --method dihedral --angle 10 -o "$w/${m}_clean10.txt" -q
  for s in $seeds; do "$M" noise "$w/$m.off" -o "$w/${m}_n$s.off" --sigma 0.05 --seed "$s" -q; done
done
paper=(--method fpmd --t 0.8 --tau 0.3 --levels 3)  # and λ 0.1 unless a row sets it
# (denoise's presets carry their own FPMD values: `paper` rows below set the paper's.)
# label | what the row does: "noisy", "clean MU" (the clean signal rebuilt on the noisy mesh) or
# "fpmd MU ARGS..." (the residue of FPMD with the paper's settings and ARGS, rebuilt with μ = MU),
# "paper MU ARGS..." (the same through `denoise --method paper`: with the normal update of §6.3),
# "cleanfpmd MU" (FPMD of the clean mesh, rebuilt). @clean10 in ARGS: the clean mesh's vertices
# on edges that turn by more than 10°.
rows=(
  "noisy input|noisy"
  "clean signal rebuilt, μ 0.1|clean 0.1"
  "clean signal rebuilt, μ 1|clean 1"
  "clean signal rebuilt, μ 2|clean 2"
  "no features, μ 0.1|fpmd 0.1 --features none"
  "no features, μ 2|fpmd 2 --features none"
  "defaults, μ 0.1|fpmd 0.1"
  "defaults, μ 0.3|fpmd 0.3"
  "defaults, μ 1|fpmd 1"
  "defaults, μ 2|fpmd 2"
  "defaults, μ 5|fpmd 5"
  "Eq. 13 one-sided coupling, μ 2|fpmd 2 --coupling one-sided"
  "features in the k-rings, μ 2|fpmd 2 --ring-features in"
  "one-sided and in the rings (the text alone), μ 2|fpmd 2 --coupling one-sided --ring-features in"
  "feature target r_{k-1}, μ 2|fpmd 2 --feature-target level"
  "σ_s from r_{k-1}, μ 2|fpmd 2 --sigma-signal level"
  "differences from g, μ 2|fpmd 2 --difference-signal original"
  "σ_s over the coupled ring, μ 2|fpmd 2 --sigma-ring coupled"
  "λ 1 (not the paper's), μ 2|fpmd 2 --lambda 1"
  "the clean mesh's edges above 10° as features, μ 2|fpmd 2 --features @clean10"
  "FPMD of the clean mesh itself, μ 2|cleanfpmd 2"
  "weight floor 0.003, μ 2|fpmd 2 --weight-floor 0.003"
  "weight floor 0.03, μ 2|fpmd 2 --weight-floor 0.03"
  "weight floor 0.1, μ 2|fpmd 2 --weight-floor 0.1"
  "all from r_{k-1}, one-sided, in the rings, μ 2|fpmd 2 --coupling one-sided --ring-features in --feature-target level --sigma-signal level --difference-signal level"
  "§6.3 smoothing (normal update), μ 0.1|paper 0.1"
  "§6.3 smoothing (normal update), μ 1|paper 1"
  "§6.3 smoothing (normal update), μ 2|paper 2"
  "§6.3 smoothing, the text alone, μ 2|paper 2 --coupling one-sided --ring-features in"
)
csv=$out/fpmd_fidelity.csv
echo "row,mesh,ea_degrees,ev_x1e4,turn_degrees,corner_distance,corner_defect_degrees" > "$csv"
metrics() {  # metrics RESULT CLEAN: ea ev turn corner_distance corner_defect
  "$M" compare "$1" "$2" --json -q | /usr/bin/python3 -c '
import json, sys
r = json.load(sys.stdin); f = r["sharp_features"]
print(r["ea_degrees"], r["ev"] * 1e4, f["result_turn_degrees"], f["corner_distance"], f["result_corner_defect_degrees"])'
}
for row in "${rows[@]}"; do
  label=${row%%|*}
  spec=${row#*|}
  read -r kind mu rest <<< "$spec"
  [[ $rest == *--lambda* ]] || rest="--lambda 0.1 $rest"
  for m in $models; do
    vals=()
    for s in $seeds; do
      noisy=$w/${m}_n$s.off
      args=${rest//@clean10/$w/${m}_clean10.txt}
      case $kind in
        noisy) res=$noisy ;;
        clean)
          res=$w/clean_$s.off
          "$M" reconstruct "$noisy" "$w/${m}_clean_signal.ply" --laplacian-target paper --mu "$mu" -o "$res" -q ;;
        fpmd)
          # shellcheck disable=SC2086
          "$M" decompose "$noisy" "${paper[@]}" $args --laplacian-target paper --mu "$mu" -o "$w/d.ply" --meshes "$w/d" -q
          res=$w/d/${m}_n${s}_residue.ply ;;
        cleanfpmd)
          # shellcheck disable=SC2086
          "$M" decompose "$w/$m.off" "${paper[@]}" $args --laplacian-target paper --mu "$mu" -o "$w/d.ply" --meshes "$w/d" -q
          res=$w/d/${m}_residue.ply ;;
        paper)
          res=$w/p.off
          # shellcheck disable=SC2086
          "$M" denoise "$noisy" --method paper --preset cad --t 0.8 --tau 0.3 --weight-floor 0.01 \
            --feature-target original --mu "$mu" --noise none $args -o "$res" -q ;;
      esac
      vals+=("$(metrics "$res" "$w/$m.off")")
    done
    printf '%s\n' "${vals[@]}" | awk -v label="$label" -v m="$m" '
      { for (i = 1; i <= 5; i++) s[i] += $i; n++ }
      END { printf "\"%s\",%s,%.2f,%.2f,%.2f,%.3f,%.1f\n", label, m, s[1]/n, s[2]/n, s[3]/n, s[4]/n, s[5]/n }' >> "$csv"
  done
done
/usr/bin/python3 - "$csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
order = []
for r in rows:
    if r["row"] not in order: order.append(r["row"])
cell = {(r["row"], r["mesh"]): r for r in rows}
print("| reading | octahedron: Ea ° / Ev ×1e4 / edge turn ° / corner dist. / defect ° | fandisk: Ea ° / Ev ×1e4 / edge turn ° / corner dist. / defect ° |")
print("|---|---|---|")
for o in order:
    def f(m):
        r = cell[(o, m)]
        return "%s / %s / %s / %s / %s" % (r["ea_degrees"], r["ev_x1e4"], r["turn_degrees"], r["corner_distance"], r["corner_defect_degrees"])
    print("| %s | %s | %s |" % (o, f("octahedron"), f("fandisk")))
PY
