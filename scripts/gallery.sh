#!/usr/bin/env bash
# The gallery (docs/gallery.md): the paper's figures made again with meshemd from CGAL's
# meshes, rendered by `meshemd render` into docs/img/gallery/: Fig. 3-8 and 10-13, the
# feature-preserving filters, the noise bound and the tangential relaxation.
# Usage: bash scripts/gallery.sh [OUT_DIR]   (default docs/img/gallery; about 2 minutes, most of
# it MeshDenoiser, which scripts/install_peers.sh installs; without it Fig. 12-13 leave it out)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/docs/img/gallery}
M=$root/build/app/meshemd
[ -x "$M" ] || bash "$root/scripts/build.sh"
data=$root/data/cgal/meshes
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

# Fig. 3: EMD of lion's signal, 3 IMFs: the input, the residue, and each IMF added to it.
"$M" decompose "$data/lion.off" -o "$work/lion.ply" --meshes "$work/lion" -q
"$M" render "$work/lion.ply" "$work/lion/lion_residue.ply" "$work/lion/lion_imf1.ply" "$work/lion/lion_imf2.ply" \
  "$work/lion/lion_imf3.ply" --field signal --view 0,10 --size 1500x420 \
  --titles "signal s (input),residue r3,IMF1 + r3,IMF2 + r3,IMF3 + r3" -o "$out/fig3_lion_emd.png" -q

caption() {  # caption RESULT CLEAN: "Ea 1.45°  Ev 0.33e-3" against the clean mesh
  local r ea ev
  r=$("$M" compare "$1" "$2" --json -q)
  ea=$(printf '%s' "$r" | sed -n 's/.*"ea_degrees": \([-0-9.e+]*\).*/\1/p')
  ev=$(printf '%s' "$r" | sed -n 's/.*"ev": \([-0-9.e+]*\).*/\1/p')
  printf 'Ea %.2f°  Ev %.2fe-3' "$ea" "$(awk "BEGIN { print $ev * 1000 }")"
}
edge_caption() {  # edge_caption RESULT CLEAN: Ea, Ev and the turn at the clean mesh's sharp edges
  "$M" compare "$1" "$2" --json -q | /usr/bin/python3 -c '
import json, sys
r = json.load(sys.stdin); f = r["sharp_features"]
print("Ea %.2f°  Ev %.2fe-4  edges %.1f°" % (r["ea_degrees"], r["ev"] * 1e4, f["result_turn_degrees"]))'
}

# Fig. 4 and 5: FPMD at the paper's settings (Table 1: t 0.8, τ 0.3, λ 0.1, 3 levels; the
# features detected) of the octahedron with 4098 vertices (the paper's count) and of fandisk,
# each with Gaussian noise of 0.05 mean edge lengths (the captions' "5 %"), seed 1: clean,
# noisy, the third residue without and with the features, rebuilt with Eq. 16 at μ 2, and with
# μ 0.1 (Table 1's); first row the meshes, second row their signals (docs/fpmd.md).
"$M" generate octahedron --subdivide 5 -o "$work/octahedron.off" -q
cp "$data/fandisk.off" "$work/fandisk.off"
fpmd_figure() {  # fpmd_figure NAME VIEW FIG
  local m=$1 view=$2 fig=$3 w=$work/$1 panels=() caps=""
  mkdir -p "$w"
  "$M" noise "$work/$m.off" -o "$w/noisy.off" --sigma 0.05 --seed 1 -q
  "$M" signal "$work/$m.off" -o "$w/clean.ply" -q
  "$M" signal "$w/noisy.off" -o "$w/noisy.ply" -q
  local fp=(--method fpmd --t 0.8 --tau 0.3 --lambda 0.1 --laplacian-target paper -q)
  "$M" decompose "$w/noisy.off" "${fp[@]}" --features none --mu 2 -o "$w/nf.ply" --meshes "$w/nf"
  "$M" decompose "$w/noisy.off" "${fp[@]}" --mu 2 -o "$w/f.ply" --meshes "$w/f"
  "$M" decompose "$w/noisy.off" "${fp[@]}" --mu 0.1 -o "$w/f01.ply" --meshes "$w/f01"
  panels=("$w/clean.ply" "$w/noisy.ply" "$w/nf/noisy_residue.ply" "$w/f/noisy_residue.ply" "$w/f01/noisy_residue.ply")
  for p in "${panels[@]}"; do caps+="$(edge_caption "$p" "$work/$m.off"),"; done
  local titles="$m,noise K = 0.05,r3 without features (μ 2),r3 with features (μ 2),r3 with features (μ 0.1)"
  "$M" render "${panels[@]}" --view "$view" --size 2000x470 --flat --feature-edges 40 --no-colorbar \
    --titles "$titles" --captions "${caps%,}" -o "$out/${fig}.png" -q
  "$M" render "${panels[@]}" --field signal --view "$view" --size 2000x500 --titles "$titles" \
    -o "$out/${fig}_signal.png" -q
}
fpmd_figure octahedron 30,25 fig4_octahedron_fpmd
fpmd_figure fandisk 40,25 fig5_fandisk_fpmd_features

# Fig. 6: detected features (voting, the defaults) on the clean fandisk and on the noisy copy of
# Fig. 5.
"$M" features "$data/fandisk.off" -o "$work/fan_feat.ply" -q
"$M" features "$work/fandisk/noisy.off" -o "$work/fan_noisy_feat.ply" -q
"$M" render "$work/fan_feat.ply" "$work/fan_noisy_feat.ply" --field feature --colormap viridis --range 0,1 \
  --view 40,25 --size 1100x500 --no-colorbar --titles "features of fandisk,features of fandisk with noise K = 0.05" \
  -o "$out/fig6_fandisk_features.png" -q

# Fig. 7: residues of an open mesh (lion, 5 boundary loops): coordinate EMD, ours with the
# boundary treated as the interior (plain Laplacian rows, nu = mu = 0.1), and ours (normal-plane
# boundary rows of §3, nu = 1).
"$M" decompose "$data/lion.off" --method coords -o "$work/lion_c.ply" --meshes "$work/lc" -q
"$M" decompose "$data/lion.off" --boundary-rows plain --nu 0.1 -o "$work/lion_p.ply" --meshes "$work/lp" -q
"$M" decompose "$data/lion.off" -o "$work/lion_o.ply" --meshes "$work/lo" -q
"$M" render "$data/lion.off" "$work/lc/lion_coords_residue.ply" "$work/lp/lion_residue.ply" "$work/lo/lion_residue.ply" \
  --view 0,10 --size 1500x450 --feature-edges 180 --no-colorbar \
  --titles "lion (open),coordinate EMD residue,ours: plain boundary rows and nu = 0.1,ours: §3 rows and nu = 1" \
  -o "$out/fig7_lion_open_residues.png" -q

# Fig. 8: the preset gain tuples on lion, ours against coordinate EMD, in the mesh's pose and in
# a rotated one (40 degrees about x, then 25 about y), each result turned back for the picture:
# coordinate EMD depends on the pose, ours does not.
rotate() {  # rotate IN OUT [inverse]
  /usr/bin/python3 - "$@" <<'PY'
import math, sys
tok = open(sys.argv[1]).read().split()
nv, nf = int(tok[1]), int(tok[2]); p = 4
a, b = math.radians(40), math.radians(25)
rx = [[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]]
ry = [[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]]
R = [[sum(ry[i][k] * rx[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
if len(sys.argv) > 3:
    R = [[R[j][i] for j in range(3)] for i in range(3)]
out = ["OFF", "%d %d 0" % (nv, nf)]
for i in range(nv):
    v = [float(t) for t in tok[p:p + 3]]; p += 3
    out.append("%.17g %.17g %.17g" % tuple(sum(R[r][c] * v[c] for c in range(3)) for r in range(3)))
for f in range(nf):
    k = int(tok[p]); out.append(" ".join(tok[p:p + k + 1])); p += k + 1
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
}
rotate "$data/lion.off" "$work/lion_rot.off"
presets=(low-pass high-enhancement band-stop band-enhancement)
for pose in lion lion_rot; do
  src=$data/lion.off; [ $pose = lion_rot ] && src=$work/lion_rot.off
  args=(); for p in "${presets[@]}"; do args+=(--preset "$p"); done
  "$M" filter "$src" -o "$work/${pose}_ours.off" "${args[@]}" -q
  "$M" filter "$src" -o "$work/${pose}_coords.off" --method coords "${args[@]}" -q
done
for i in 1 2 3 4; do for m in ours coords; do rotate "$work/lion_rot_${m}_$i.off" "$work/lion_back_${m}_$i.off" inverse; done; done
"$M" render "$work"/lion_ours_{1,2,3,4}.off "$work"/lion_back_ours_{1,2,3,4}.off \
  "$work"/lion_coords_{1,2,3,4}.off "$work"/lion_back_coords_{1,2,3,4}.off \
  --columns 4 --view 0,10 --size 1600x1500 --no-colorbar \
  --titles "ours: low-pass,ours: high-enhancement,ours: band-stop,ours: band-enhancement,ours rotated: low-pass,ours rotated: high-enhancement,ours rotated: band-stop,ours rotated: band-enhancement,coordinate EMD: low-pass,coordinate EMD: high-enhancement,coordinate EMD: band-stop,coordinate EMD: band-enhancement,coordinate EMD rotated: low-pass,coordinate EMD rotated: high-enhancement,coordinate EMD rotated: band-stop,coordinate EMD rotated: band-enhancement" \
  -o "$out/fig8_lion_filters_poses.png" -q

pose_change() {  # largest distance between the filter of the mesh and of its rotated copy / diagonal
  /usr/bin/python3 - "$@" <<'PY'
import sys
def pts(path):
    tok = open(path).read().split(); nv = int(tok[1])
    return [tuple(float(t) for t in tok[4 + 3 * i:7 + 3 * i]) for i in range(nv)]
a, b = pts(sys.argv[1]), pts(sys.argv[2])
lo = [min(p[k] for p in a) for k in range(3)]; hi = [max(p[k] for p in a) for k in range(3)]
diag = sum((h - l) ** 2 for h, l in zip(hi, lo)) ** 0.5
print("%.2e" % (max(sum((p[k] - q[k]) ** 2 for k in range(3)) ** 0.5 for p, q in zip(a, b)) / diag))
PY
}
echo "Fig. 8, band enhancement, largest change between the two poses / diagonal: ours $(pose_change "$work/lion_ours_4.off" "$work/lion_back_ours_4.off"), coordinate EMD $(pose_change "$work/lion_coords_4.off" "$work/lion_back_coords_4.off")"

# Fig. 10: local filtering: high enhancement inside a ball around the lion's face, the rest
# unchanged, blended over 5 mean edge lengths.
centre=$(/usr/bin/python3 - "$data/lion.off" <<'PY'
import sys
tok = open(sys.argv[1]).read().split()
nv = int(tok[1]); pts = [tuple(float(t) for t in tok[4 + 3 * i:7 + 3 * i]) for i in range(nv)]
lo = [min(p[k] for p in pts) for k in range(3)]; hi = [max(p[k] for p in pts) for k in range(3)]
# the front-most point (largest z) of the upper half: the face
top = [p for p in pts if p[1] > (lo[1] + hi[1]) / 2]
c = max(top, key=lambda p: p[2])
print("%.6g,%.6g,%.6g,%.6g" % (c[0], c[1], c[2], 0.3 * (hi[1] - lo[1])))
PY
)
"$M" filter "$data/lion.off" -o "$work/lion_local.ply" --preset high-enhancement --region-sphere "$centre" -q
"$M" filter "$data/lion.off" -o "$work/lion_global.ply" --preset high-enhancement -q
"$M" signal "$data/lion.off" -o "$work/lion_s.ply" -q
"$M" render "$work/lion_s.ply" "$work/lion_global.ply" "$work/lion_local.ply" --field signal --view 0,10 \
  --size 1200x450 --titles "lion,high enhancement everywhere,high enhancement in a ball at the face" \
  -o "$out/fig10_lion_local.png" -q

# Fig. 11: detail transfer between two meshes of one connectivity: lion's detail (IMF 1-2) onto
# a bent, smoothed lion (low-pass, then bent about the y axis).
"$M" filter "$data/lion.off" -o "$work/lion_lp.off" --gains 0,0,1 -q
/usr/bin/python3 - "$work/lion_lp.off" "$work/lion_bent.off" <<'PY'
import math, sys
tok = open(sys.argv[1]).read().split()
nv, nf = int(tok[1]), int(tok[2]); p = 4
pts = []
for i in range(nv):
    pts.append([float(t) for t in tok[p:p + 3]]); p += 3
ys = [q[1] for q in pts]; lo, hi = min(ys), max(ys)
out = ["OFF", "%d %d 0" % (nv, nf)]
for x, y, z in pts:
    a = 0.6 * (y - lo) / (hi - lo)  # up to 0.6 rad about y, growing with height
    out.append("%.17g %.17g %.17g" % (x * math.cos(a) + z * math.sin(a), y, -x * math.sin(a) + z * math.cos(a)))
for f in range(nf):
    k = int(tok[p]); out.append(" ".join(tok[p:p + k + 1])); p += k + 1
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
"$M" transfer "$data/lion.off" "$work/lion_bent.off" -o "$work/lion_bent_detail.off" --levels 2 -q
"$M" render "$data/lion.off" "$work/lion_bent.off" "$work/lion_bent_detail.off" --view 0,10 --size 1200x450 \
  --no-colorbar --titles "source: lion,target: smoothed and bent,target + the source's IMF 1-2" \
  -o "$out/fig11_lion_transfer.png" -q

# Fig. 12-13: denoising against the baselines, Ea/Ev under each panel: fandisk (CAD, K = 0.2)
# and bunny (scan, K = 0.2).
for spec in "fandisk:$data/fandisk.off:fig12" "bunny00:$data/bunny00.off:fig13"; do
  name=${spec%%:*}; rest=${spec#*:}; clean=${rest%%:*}; fig=${rest##*:}
  "$M" noise "$clean" -o "$work/${name}_n.off" --sigma 0.2 --seed 1 -q
  "$M" denoise "$work/${name}_n.off" -o "$work/${name}_ours.off" -q
  "$M" denoise "$work/${name}_n.off" -o "$work/${name}_lap.off" --method laplacian-features -q
  "$M" denoise "$work/${name}_n.off" -o "$work/${name}_bil.off" --method bilateral -q
  panels=("$work/${name}_n.off" "$work/${name}_ours.off" "$work/${name}_lap.off" "$work/${name}_bil.off")
  titles="noise K = 0.2,ours (hybrid; preset auto),Laplacian + features,bilateral (Fleishman)"
  if command -v MeshDenoiser >/dev/null; then
    cp "$root/scripts/meshdenoiser.txt" "$work/msd.txt"
    MeshDenoiser "$work/msd.txt" "$work/${name}_n.off" "$work/${name}_msd.off" >/dev/null 2>&1
    panels+=("$work/${name}_msd.off"); titles+=",MeshDenoiser"
  fi
  caps=""; for p in "${panels[@]}"; do caps+="$(caption "$p" "$clean"),"; done
  view=40,25; [ "$name" = bunny00 ] && view=0,5
  "$M" render "${panels[@]}" --view "$view" --size 2000x480 --no-colorbar --titles "$titles" --captions "${caps%,}" \
    -o "$out/${fig}_${name}_denoise.png" -q
done

# Feature-preserving filters (docs/filters.md): fandisk, band enhancement and low-pass by plain
# EMD and by FPMD with the features held.
"$M" filter "$data/fandisk.off" -o "$work/fan_emd.off" --preset band-enhancement --preset low-pass -q
"$M" filter "$data/fandisk.off" -o "$work/fan_fpmd.off" --method fpmd --preset band-enhancement --preset low-pass -q
"$M" render "$data/fandisk.off" "$work/fan_emd_1.off" "$work/fan_fpmd_1.off" "$work/fan_emd_2.off" "$work/fan_fpmd_2.off" \
  --view 40,25 --size 2000x470 --feature-edges 40 --no-colorbar \
  --titles "fandisk,band enhancement: EMD,band enhancement: FPMD + features held,low-pass: EMD,low-pass: FPMD + features held" \
  -o "$out/filters_fandisk.png" -q

# The noise bound and the detail gate (docs/denoise.md): a clean lion through `denoise` with and
# without them, and with noise K = 0.1, captions against the clean mesh.
"$M" denoise "$data/lion.off" -o "$work/lion_dn.off" -q 2>/dev/null
"$M" denoise "$data/lion.off" -o "$work/lion_free.off" --noise none --detail-gate off -q
"$M" noise "$data/lion.off" -o "$work/lion_n.off" --sigma 0.1 --seed 1 -q
"$M" denoise "$work/lion_n.off" -o "$work/lion_n_dn.off" -q
panels=("$data/lion.off" "$work/lion_dn.off" "$work/lion_free.off" "$work/lion_n.off" "$work/lion_n_dn.off")
caps=""; for p in "${panels[@]}"; do caps+="$(caption "$p" "$data/lion.off"),"; done
"$M" render "${panels[@]}" --view 0,10 --size 2000x470 --no-colorbar \
  --titles "clean lion,denoise (noise bound and detail gate),denoise --noise none --detail-gate off,noise K = 0.1,denoise of the noisy lion" \
  --captions "${caps%,}" -o "$out/noise_bound_lion.png" -q


# Tangential relaxation (docs/denoise.md): camel with noise K = 0.2 through `denoise` without
# and with it, flat shaded: the in-surface noise the vertex update leaves tilts faces. Captions
# against the clean mesh.
"$M" noise "$data/camel.off" -o "$work/camel_n.off" --sigma 0.2 --seed 1 -q
"$M" denoise "$work/camel_n.off" -o "$work/camel_t0.off" --tangential 0 -q
"$M" denoise "$work/camel_n.off" -o "$work/camel_t1.off" -q
panels=("$data/camel.off" "$work/camel_n.off" "$work/camel_t0.off" "$work/camel_t1.off")
caps=""; for p in "${panels[@]}"; do caps+="$(caption "$p" "$data/camel.off"),"; done
"$M" render "${panels[@]}" --view 30,15 --size 1800x560 --flat --zoom 1.8 --no-colorbar \
  --titles "clean camel,noise K = 0.2,denoise --tangential 0,denoise (1 tangential step)" \
  --captions "${caps%,}" -o "$out/tangential_camel.png" -q

# The noise bound's per-vertex hold (docs/denoise.md): blade (thinner than one edge length, with
# slivers) with noise K = 0.05, where the reconstruction throws a few vertices far away; without
# the hold the RMS bound pulls the whole result back to the noisy input. Turned a quarter about z
# (x, y -> y, -x) to lie along the panels; captions against the clean mesh.
"$M" noise "$data/blade.off" -o "$work/blade_n.off" --sigma 0.05 --seed 11 -q
"$M" denoise "$work/blade_n.off" -o "$work/blade_free.off" --noise-vertex-factor 1000 -q 2>/dev/null
"$M" denoise "$work/blade_n.off" -o "$work/blade_held.off" -q 2>/dev/null
caps=""
for m in "$data/blade.off" "$work/blade_n.off" "$work/blade_free.off" "$work/blade_held.off"; do
  caps+="$(caption "$m" "$data/blade.off"),"
  /usr/bin/python3 - "$m" "$work/$(basename "${m%.off}")_turned.off" <<'PY'
import sys
tok = open(sys.argv[1]).read().split()
nv, nf = int(tok[1]), int(tok[2]); p = 4
out = ["OFF", "%d %d 0" % (nv, nf)]
for i in range(nv):
    x, y, z = (float(t) for t in tok[p:p + 3]); p += 3
    out.append("%.17g %.17g %.17g" % (y, -x, z))
for f in range(nf):
    k = int(tok[p]); out.append(" ".join(tok[p:p + k + 1])); p += k + 1
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
done
"$M" render "$work/blade_turned.off" "$work/blade_n_turned.off" "$work/blade_free_turned.off" "$work/blade_held_turned.off" \
  --columns 1 --view 0,30 --size 1800x1000 --flat --no-colorbar \
  --titles "clean blade,noise K = 0.05,denoise without the per-vertex hold (--noise-vertex-factor 1000),denoise" \
  --captions "${caps%,}" -o "$out/noise_bound_blade.png" -q

echo "gallery: $(ls "$out" | wc -l) images in $out"

