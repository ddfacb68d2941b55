#!/usr/bin/env bash
# The gallery (docs/gallery.md): the paper's figures made again with meshemd from CGAL's
# meshes, rendered by `meshemd render` into docs/img/gallery/. So far Fig. 3 and Fig. 4.
# Usage: bash scripts/gallery.sh [OUT_DIR]   (default docs/img/gallery; about 10 s)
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

# Fig. 4: FPMD (the paper's parameters: t 0.8, tau 0.6, lambda 0.1, 3 levels) of an octahedron
# with 4098 vertices (the paper's count) and Gaussian noise of 0.1 mean edge lengths.
"$M" generate octahedron --subdivide 5 -o "$work/octa.off" -q
"$M" noise "$work/octa.off" -o "$work/octa_noisy.off" --sigma 0.1 --seed 1 -q
"$M" decompose "$work/octa_noisy.off" --method fpmd -o "$work/octa_fpmd.ply" --meshes "$work/octa" -q
"$M" render "$work/octa_fpmd.ply" "$work/octa/octa_noisy_imf1.ply" "$work/octa/octa_noisy_imf2.ply" \
  "$work/octa/octa_noisy_imf3.ply" "$work/octa/octa_noisy_residue.ply" --field signal --view 30,25 --size 1500x400 \
  --titles "noisy input (K = 0.1),D1 + r,D2 + r,D3 + r,residue r" -o "$out/fig4_octahedron_fpmd.png" -q
quality() {  # Ea and Ev of a mesh against the clean octahedron
  "$M" compare "$1" "$work/octa.off" --json -q |
    /usr/bin/python3 -c "import json,sys; r=json.load(sys.stdin); print('Ea %.2f deg, Ev %.2e' % (r['ea_degrees'], r['ev']))"
}
echo "gallery: $(ls "$out" | wc -l) images in $out"
echo "Fig. 4 against the clean octahedron: noisy $(quality "$work/octa_noisy.off"), FPMD residue $(quality "$work/octa/octa_noisy_residue.ply")"
