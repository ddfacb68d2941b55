#!/usr/bin/env bash
# Bad input: one-line error naming the file, non-zero exit, nothing written, input untouched.
set -uo pipefail
out=$1
rm -rf "$out"; mkdir -p "$out"
passed=0 failed=0
check() {  # check NAME EXPECTED_SUBSTRING -- command...
  local name=$1 want=$2; shift 3
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 0 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && [[ "$err" == *"$want"* ]]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); echo "FAIL $name: rc=$rc err=<$err>"
  fi
}
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n' > "$out/bad_index.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' > "$out/short.off"
printf 'this is not a mesh\n' > "$out/garbage.ply"
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n3 1 3 2\n' > "$out/ok.off"
cp "$out/ok.off" "$out/ok_copy.off"
check missing "nope.off" -- "$MESHEMD" info "$out/nope.off"
check bad_index "bad_index.off" -- "$MESHEMD" signal "$out/bad_index.off" -o "$out/x1.ply"
check short "short.off" -- "$MESHEMD" signal "$out/short.off" -o "$out/x2.ply"
check garbage "garbage.ply" -- "$MESHEMD" info "$out/garbage.ply"
check overwrite "refusing to overwrite" -- "$MESHEMD" reconstruct "$out/ok.off" "$out/ok.off" -o "$out/ok.off"
check not_ply "must be .ply" -- "$MESHEMD" signal "$out/ok.off" -o "$out/x3.off"
check no_folder "does not exist" -- "$MESHEMD" signal "$out/ok.off" -o "$out/no/such/x4.ply"
"$MESHEMD" signal "$out/ok.off" -o "$out/ok_signal.ply" -q
check no_field "no vertex field named 'curv'" -- "$MESHEMD" reconstruct "$out/ok.off" "$out/ok_signal.ply" --field curv -o "$out/x5.off"
check bad_mu "mu must be" -- "$MESHEMD" reconstruct "$out/ok.off" "$out/ok_signal.ply" --mu -2 -o "$out/x6.off"
check bad_ext "unknown mesh format" -- "$MESHEMD" signal "$out/ok.off" -o "$out/x7.xyz"
# EMD commands.
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$out/tri.off"
check transfer_conn "same connectivity" -- "$MESHEMD" transfer "$out/ok.off" "$out/tri.off" -o "$out/x8.off"
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n3 1 2 3\n' > "$out/ok_flip.off"
check transfer_faces "face list differs" -- "$MESHEMD" transfer "$out/ok.off" "$out/ok_flip.off" -o "$out/x9.off"
check bad_gains "bad gain" -- "$MESHEMD" filter "$out/ok.off" -o "$out/x10.off" --gains 1,a,1
check bad_preset "unknown filter preset" -- "$MESHEMD" filter "$out/ok.off" -o "$out/x11.off" --preset loud
check no_filter "at least one" -- "$MESHEMD" filter "$out/ok.off" -o "$out/x12.off"
check bad_levels "levels must be" -- "$MESHEMD" decompose "$out/ok.off" -o "$out/x13.ply" --levels 0
printf '0 1\n99\n' > "$out/region.txt"
check bad_region "out of range" -- "$MESHEMD" filter "$out/ok.off" -o "$out/x14.off" --gains 1,2,1 --region-vertices "$out/region.txt"
check bad_sigma "noise sigma" -- "$MESHEMD" noise "$out/ok.off" -o "$out/x15.off" --sigma -1
check bad_tau "tau must be" -- "$MESHEMD" denoise "$out/ok.off" -o "$out/x16.off" --tau 0
check bad_features "cannot open vertex list" -- "$MESHEMD" denoise "$out/ok.off" -o "$out/x17.off" --features "$out/nolist.txt"
check bad_vertex_update "vertex update iterations" -- "$MESHEMD" denoise "$out/ok.off" -o "$out/x18.off" --vertex-update -1
check bad_vu_sigma_scale "sigma scale must be >= 0" -- "$MESHEMD" denoise "$out/ok.off" -o "$out/x18b.off" --vertex-update-sigma-scale -1
check bad_preset "preset" -- "$MESHEMD" denoise "$out/ok.off" -o "$out/x18c.off" --preset round
check bad_fpmd_features "out of range" -- "$MESHEMD" decompose "$out/ok.off" -o "$out/x18d.ply" --method fpmd --features "$out/region.txt"
check compare_conn "connectivity differs" -- "$MESHEMD" compare "$out/ok.off" "$out/tri.off"
for x in x1.ply x2.ply x3.off x5.off x6.off x7.xyz x8.off x9.off x10.off x11.off x12.off x13.ply x14.off x15.off x16.off x17.off x18.off x18b.off x18c.off x18d.ply; do
  if [ -e "$out/$x" ]; then failed=$((failed + 1)); echo "FAIL: $x was written"; else passed=$((passed + 1)); fi
done
if ls "$out" | grep -q '\.tmp\.'; then failed=$((failed + 1)); echo "FAIL: temporary left"; else passed=$((passed + 1)); fi
if cmp -s "$out/ok.off" "$out/ok_copy.off"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: input modified"; fi
echo "cli_errors: $passed passed, $failed failed"
[ $failed -eq 0 ]
