#!/usr/bin/env bash
# The main job on the embedded default mesh: fandisk from CGAL's data set (installed by
# scripts/setup.sh). Usage: main_job.sh MESHEMD_BINARY DATA_DIR OUT_DIR
# info -> signal -> reconstruct -> decompose (EMD, FPMD) -> filter (on lion; fandisk with the
# features held) -> noise -> denoise
# -> compare, with pictures of the filters and of the denoising (meshemd render).
set -euo pipefail
bin=$1 data=$2 out=$3
mesh="$data/fandisk.off"
mkdir -p "$out"
"$bin" info "$mesh"
"$bin" signal "$mesh" -o "$out/fandisk_signal.ply" --json > "$out/signal.json"
# Rebuild the surface from the signal (s' = s): the delta target gives the mesh back.
"$bin" reconstruct "$mesh" "$out/fandisk_signal.ply" --field signal -o "$out/fandisk_rebuilt.off" \
  --laplacian-target delta --json > "$out/reconstruct_delta.json"
"$bin" reconstruct "$mesh" "$out/fandisk_signal.ply" --field signal -o "$out/fandisk_rebuilt_paper.off" \
  --laplacian-target paper --json > "$out/reconstruct_paper.json"
# EMD of the signal into 3 IMFs + residue, with the meshes of each IMF + residue (Fig. 3).
mkdir -p "$out/fandisk_levels"
"$bin" decompose "$mesh" -o "$out/fandisk_emd.ply" --meshes "$out/fandisk_levels" --json > "$out/decompose.json"
# The feature-preserving decomposition (FPMD, Algorithm 2; the paper's Fig. 5 parameters for
# CAD): levels, residue and the detected feature vertices as fields, residue mesh in the folder.
mkdir -p "$out/fandisk_fpmd_levels"
"$bin" decompose "$mesh" -o "$out/fandisk_fpmd.ply" --method fpmd --tau 0.3 --meshes "$out/fandisk_fpmd_levels" \
  --json > "$out/decompose_fpmd.json"
# Filters from one decomposition and one factorisation: band enhancement and low-pass. EMD
# filters suit organic detail, so they are shown on CGAL's lion (a CAD model's sharp edges are
# signal too, and plain EMD filters round them).
"$bin" filter "$data/lion.off" -o "$out/lion_filtered.ply" --preset band-enhancement --preset low-pass \
  --json > "$out/filter.json"
"$bin" signal "$data/lion.off" -o "$out/lion_signal.ply" -q
"$bin" render "$out/lion_signal.ply" "$out/lion_filtered_1.ply" "$out/lion_filtered_2.ply" --field signal \
  --view 0,10 --size 1200x450 --titles "lion,band enhancement (1 2.5 1),low-pass (0 0.5 1)" \
  -o "$out/lion_filters.png" -q
# The CAD model's filter: FPMD levels with the sharp features held (docs/filters.md), beside
# plain EMD's band enhancement, which bends its edges.
"$bin" filter "$mesh" -o "$out/fandisk_fpmd_band.ply" --method fpmd --preset band-enhancement \
  --json > "$out/filter_fpmd.json"
"$bin" filter "$mesh" -o "$out/fandisk_emd_band.ply" --preset band-enhancement -q
"$bin" render "$mesh" "$out/fandisk_emd_band.ply" "$out/fandisk_fpmd_band.ply" --view 40,25 --size 1200x450 \
  --feature-edges 40 --no-colorbar --titles "fandisk,band enhancement: EMD,band enhancement: FPMD + features held" \
  -o "$out/fandisk_filters.png" -q
# Denoising: noise of 0.1 mean edge lengths, FPMD denoising, quality against the clean mesh.
"$bin" noise "$mesh" -o "$out/fandisk_noisy.off" --sigma 0.1 --seed 1
"$bin" denoise "$out/fandisk_noisy.off" -o "$out/fandisk_denoised.off" --json > "$out/denoise.json"
echo "noisy:    $("$bin" compare "$out/fandisk_noisy.off" "$mesh")"
echo "denoised: $("$bin" compare "$out/fandisk_denoised.off" "$mesh")"
"$bin" compare "$out/fandisk_denoised.off" "$mesh" --json > "$out/compare.json"
caption() {  # "Ea 1.45°, Ev 0.33e-3" against the clean mesh
  local r ea ev
  r=$("$bin" compare "$1" "$mesh" --json)
  ea=$(printf '%s' "$r" | sed -n 's/.*"ea_degrees": \([-0-9.e+]*\).*/\1/p')
  ev=$(printf '%s' "$r" | sed -n 's/.*"ev": \([-0-9.e+]*\).*/\1/p')
  printf 'Ea %.2f°  Ev %.2fe-3' "$ea" "$(awk "BEGIN { print $ev * 1000 }")"
}
"$bin" render "$mesh" "$out/fandisk_noisy.off" "$out/fandisk_denoised.off" --view 40,25 --size 1200x450 \
  --feature-edges 40 --titles "fandisk,noise K = 0.1,denoised" \
  --captions ",$(caption "$out/fandisk_noisy.off"),$(caption "$out/fandisk_denoised.off")" -o "$out/fandisk_denoise.png" -q
echo "main job: outputs in $out:"
ls -l "$out"
