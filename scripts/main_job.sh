#!/usr/bin/env bash
# The main job on the embedded default mesh: fandisk from CGAL's data set (installed by
# scripts/setup.sh). Usage: main_job.sh MESHEMD_BINARY DATA_DIR OUT_DIR
# info -> signal -> reconstruct -> decompose (EMD, FPMD) -> filter -> noise -> denoise -> compare.
set -euo pipefail
bin=$1 data=$2 out=$3
mesh="$data/fandisk.off"
mkdir -p "$out"
"$bin" info "$mesh"
"$bin" signal "$mesh" -o "$out/fandisk_signal.ply" --json > "$out/signal.json"
# Rebuild the surface from the signal (s' = s): the delta target gives the mesh back.
"$bin" reconstruct "$mesh" "$out/fandisk_signal.ply" --field signal -o "$out/fandisk_rebuilt.off" \
  --target delta --json > "$out/reconstruct_delta.json"
"$bin" reconstruct "$mesh" "$out/fandisk_signal.ply" --field signal -o "$out/fandisk_rebuilt_paper.off" \
  --target paper --json > "$out/reconstruct_paper.json"
# EMD of the signal into 3 IMFs + residue, with the meshes of each IMF + residue (Fig. 3).
mkdir -p "$out/fandisk_levels"
"$bin" decompose "$mesh" -o "$out/fandisk_emd.ply" --meshes "$out/fandisk_levels" --json > "$out/decompose.json"
# The feature-preserving decomposition (FPMD, Algorithm 2; the paper's Fig. 5 parameters for
# CAD): levels, residue and the detected feature vertices as fields, residue mesh in the folder.
mkdir -p "$out/fandisk_fpmd_levels"
"$bin" decompose "$mesh" -o "$out/fandisk_fpmd.ply" --method fpmd --tau 0.3 --meshes "$out/fandisk_fpmd_levels" \
  --json > "$out/decompose_fpmd.json"
# Filters from one decomposition and one factorisation: band enhancement and low-pass.
"$bin" filter "$mesh" -o "$out/fandisk_filtered.ply" --preset band-enhancement --preset low-pass \
  --json > "$out/filter.json"
# Denoising: noise of 0.1 mean edge lengths, FPMD denoising, quality against the clean mesh.
"$bin" noise "$mesh" -o "$out/fandisk_noisy.off" --sigma 0.1 --seed 1
"$bin" denoise "$out/fandisk_noisy.off" -o "$out/fandisk_denoised.off" --json > "$out/denoise.json"
echo "noisy:    $("$bin" compare "$out/fandisk_noisy.off" "$mesh")"
echo "denoised: $("$bin" compare "$out/fandisk_denoised.off" "$mesh")"
"$bin" compare "$out/fandisk_denoised.off" "$mesh" --json > "$out/compare.json"
echo "main job: outputs in $out:"
ls -l "$out"
