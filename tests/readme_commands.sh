#!/usr/bin/env bash
# The README's quick start as a newcomer runs it: its shell block, line by line, and its Python
# block, in a scratch folder laid out as the clone's root after the set-up command (data/cgal
# and build/app, build/python linked to this build's). Each line must exit 0. The one change:
# `meshemd view` gets --port 0 (8080 may be taken on a shared machine) and is stopped once it
# prints its URL.
# Usage: readme_commands.sh SOURCE_DIR BINARY_DIR WORKDIR [PYTHON]
set -u
src=$1 bin=$2 work=$3 python=${4:-}
rm -rf "$work" && mkdir -p "$work/data" "$work/build" || exit 1
ln -s "$src/data/cgal" "$work/data/cgal"
ln -s "$bin/app" "$work/build/app"
[ -d "$bin/python" ] && ln -s "$bin/python" "$work/build/python"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAILED: $*"; }

# The fenced block after a heading: its lines, comments after '#' kept (bash drops them).
block() {  # block HEADING FENCE
  awk -v h="$1" -v f="$2" '
    $0 == h { inside = 1; next }
    inside && !started && $0 == f { started = 1; next }
    started && $0 == "```" { exit }
    started { print }' "$src/README.md"
}
shell=$(block "## Quick start" '```')
[ "$(printf '%s\n' "$shell" | grep -c .)" -ge 8 ] && ok || fail "no quick-start block found in README.md"
pythonblock=$(awk '/^```python$/ { inside = 1; next } inside && /^```$/ { exit } inside { print }' "$src/README.md")
[ -n "$pythonblock" ] && ok || fail "no python block found in README.md"

cd "$work" || exit 1
script=$work/quick_start.sh
{
  echo 'set -e'
  printf '%s\n' "$shell" | while IFS= read -r line; do
    if [[ "$line" == meshemd\ view* ]]; then
      # In the background with a free port; stopped after its URL.
      printf '%s\n' "${line%%#*} --port 0 -q 2> view.err &" 'pid=$!' \
        'for i in $(seq 600); do grep -q "meshemd view: http" view.err && break; sleep 0.1; done' \
        'grep -q "meshemd view: http" view.err || { cat view.err; exit 1; }' 'kill -TERM $pid; wait $pid'
    else
      printf '%s\n' "$line"
    fi
  done
} > "$script"
if out=$(bash "$script" 2>&1); then ok; else fail "the quick start: $out"; fi
for f in lion_emd.ply lion_f_1.ply lion_f_2.ply lion_r.ply lion_detail_back.off noisy.off fandisk_f.off denoised.off \
  lion_imf1.png; do
  [ -s "out/quick/$f" ] && ok || fail "the quick start wrote no out/quick/$f"
done
if [ -n "$python" ] && [ -d build/python ]; then
  if out=$(PYTHONPATH=build/python "$python" -c "$pythonblock
assert W.shape == V.shape and abs(W - V).max() > 0" 2>&1); then ok; else fail "the Python block: $out"; fi
fi
echo "readme_commands: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
