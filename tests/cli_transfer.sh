#!/usr/bin/env bash
# meshemd transfer across connectivities: an aligned target of another connectivity is accepted
# (closest points, misfit in the report), a moved or inverted one refused with one line naming
# the file, the misfit and the option that sets the threshold, exit 1, nothing written.
# Usage: MESHEMD=... cli_transfer.sh WORKDIR
set -uo pipefail
out=$1
rm -rf "$out"; mkdir -p "$out"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL $*"; }
check() {  # check NAME EXPECTED_SUBSTRING... -- command...
  local name=$1; shift
  local want=()
  while [ "$1" != "--" ]; do want+=("$1"); shift; done
  shift
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 1 ] || { fail "$name: rc=$rc err=<$err>"; return; }
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { fail "$name: not one line: <$err>"; return; }
  for w in "${want[@]}"; do [[ "$err" == *"$w"* ]] || { fail "$name: no '$w' in <$err>"; return; }; done
  ok
}
# OFF with every vertex moved by (d, d, d), or with every face's orientation reversed.
shift_off() { awk -v d="$2" 'NR == 2 { nv = $1 } NR > 2 && NR <= 2 + nv { $1 += d; $2 += d; $3 += d } { print }' "$1"; }
invert_off() { awk 'NR == 2 { nv = $1 } NR > 2 + nv { t = $3; $3 = $4; $4 = t } { print }' "$1"; }

"$MESHEMD" generate icosphere --subdivide 4 -o "$out/ico.off" -q || fail "generate icosphere"
"$MESHEMD" noise "$out/ico.off" -o "$out/noisy.off" --sigma 0.1 --seed 1 -q || fail "noise"
"$MESHEMD" generate uv-sphere --rings 32 --segments 64 -o "$out/uv.off" -q || fail "generate uv-sphere"
shift_off "$out/uv.off" 0.2 > "$out/uv_moved.off"      # 0.35: 10 % of the diagonal (3.46)
invert_off "$out/uv.off" > "$out/uv_inverted.off"

# Aligned, another connectivity: closest points, the misfit in the report and on stderr. The
# sphere lies nearer the noisy source than its base (which shrank), whose vertex areas it is
# compared with for the resolution.
js=$("$MESHEMD" transfer "$out/noisy.off" "$out/uv.off" -o "$out/uv_detail.ply" --json 2> "$out/stderr.txt")
rc=$?
flat=$(printf '%s' "$js" | tr -d ' \n')
if [ $rc -eq 0 ] && [ -s "$out/uv_detail.ply" ] && [[ "$flat" == *'"correspondence":"closest-point"'* ]] &&
   [[ "$flat" == *'"quantile_distance":'* ]] && [[ "$flat" == *'"max_misfit":0.02'* ]] &&
   [[ "$flat" == *'"area_reference":"source"'* ]] &&
   grep -q "misfit .* diagonals (99th percentile, threshold 0.02)" "$out/stderr.txt"; then ok
else fail "aligned: rc=$rc stderr=<$(cat "$out/stderr.txt")> json=<$flat>"; fi
grep -q "property double detail" "$out/uv_detail.ply" && ok || fail "the PLY output has no detail field"
# -q silences the misfit line.
err=$("$MESHEMD" transfer "$out/noisy.off" "$out/uv.off" -o "$out/uv_q.off" -q 2>&1 >/dev/null)
[ -z "$err" ] && ok || fail "-q printed <$err>"
# The same connectivity: vertex by vertex, as before; closest points on request.
flat=$("$MESHEMD" transfer "$out/noisy.off" "$out/ico.off" -o "$out/ico_detail.off" --json -q | tr -d ' \n')
[[ "$flat" == *'"correspondence":"vertex-index"'* ]] && [[ "$flat" != *'"misfit"'* ]] && ok ||
  fail "same connectivity: <$flat>"
flat=$("$MESHEMD" transfer "$out/noisy.off" "$out/ico.off" -o "$out/ico_cp.off" --json -q --mapping closest-point |
       tr -d ' \n')
[[ "$flat" == *'"correspondence":"closest-point"'* ]] && ok || fail "--mapping closest-point: <$flat>"

# Not aligned: one line naming the target, the misfit and the option; nothing written.
check moved "uv_moved.off (with" "noisy.off" "not aligned" "misfit 0." "threshold 0.02" "--max-misfit" -- \
  "$MESHEMD" transfer "$out/noisy.off" "$out/uv_moved.off" -o "$out/x1.off"
[ -e "$out/x1.off" ] && fail "x1.off written although refused" || ok
check inverted "uv_inverted.off (with" "not aligned" "opposed normals at 100%" "--max-opposed" -- \
  "$MESHEMD" transfer "$out/noisy.off" "$out/uv_inverted.off" -o "$out/x2.off"
# A threshold above the measured misfit accepts the moved target.
"$MESHEMD" transfer "$out/noisy.off" "$out/uv_moved.off" -o "$out/x3.off" --max-misfit 0.5 -q && ok ||
  fail "--max-misfit 0.5 refused the moved target"
check bad_misfit "--max-misfit must be a number from 0 to 100, not '-1'" -- \
  "$MESHEMD" transfer "$out/noisy.off" "$out/uv.off" -o "$out/x4.off" --max-misfit -1
check bad_opposed "--max-opposed must be a number from 0 to 1, not '2'" -- \
  "$MESHEMD" transfer "$out/noisy.off" "$out/uv.off" -o "$out/x5.off" --max-opposed 2
check over_target "refusing to overwrite" -- "$MESHEMD" transfer "$out/noisy.off" "$out/uv.off" -o "$out/uv.off"

echo "cli_transfer: $passed passed, $failed failed"
[ $failed -eq 0 ]
