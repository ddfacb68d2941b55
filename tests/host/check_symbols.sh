#!/usr/bin/env bash
# The library defines no symbol of the C library, libm, libgomp or the BLAS: the global symbols
# defined by its archive (nm --defined-only) and by a module that links it (nm -D
# --defined-only) are checked against every dynamic symbol those system libraries define.
# Usage: check_symbols.sh LIBMESHEMD.a MODULE.so
set -euo pipefail
archive=$1 module=$2
resolve() {  # the file of a shared library as the module loads it
  ldd "$module" | awk -v n="$1" '$1 ~ "^"n {print $3; exit}'
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: > "$tmp/system"
for lib in libc.so.6 libm.so.6 libgomp.so.1 libblas.so.3 libopenblas; do
  f=$(resolve "$lib")
  [ -n "$f" ] || continue
  f=$(readlink -f "$f")
  nm -D --defined-only "$f" | awk '{print $NF}' | sed 's/@.*//' >> "$tmp/system"
  echo "check_symbols: against $lib ($f)"
done
# Names every shared object defines for itself (linker-generated).
printf '%s\n' _init _fini _edata _end __bss_start _IO_stdin_used | sort -u > "$tmp/generated"
sort -u "$tmp/system" | comm -23 - "$tmp/generated" > "$tmp/forbidden"
[ -s "$tmp/forbidden" ] || { echo "check_symbols: found no system library to check against" >&2; exit 1; }
nm --defined-only -g "$archive" | awk 'NF == 3 && $2 ~ /[TDBRVWiu]/ {print $3}' | sort -u > "$tmp/archive"
nm -D --defined-only "$module" | awk '{print $NF}' | sed 's/@.*//' | sort -u > "$tmp/module"
status=0
for what in archive module; do
  comm -12 "$tmp/$what" "$tmp/forbidden" > "$tmp/clash_$what"
  n=$(wc -l < "$tmp/$what")
  if [ -s "$tmp/clash_$what" ]; then
    echo "check_symbols: the $what defines system symbols: $(tr '\n' ' ' < "$tmp/clash_$what")" >&2
    status=1
  else
    echo "check_symbols: the $what defines $n global symbols, none of them a system library's"
  fi
done
# The check itself can fail: the process runtime defines rand, srand and GOMP_parallel.
if [ -n "${RUNTIME_ARCHIVE:-}" ]; then
  nm --defined-only -g "$RUNTIME_ARCHIVE" | awk 'NF == 3 {print $3}' | sort -u | comm -12 - "$tmp/forbidden" > "$tmp/runtime"
  for s in rand srand GOMP_parallel; do
    grep -qx "$s" "$tmp/runtime" || { echo "check_symbols: the runtime archive does not define $s: the check is blind" >&2; status=1; }
  done
  echo "check_symbols: the runtime archive defines $(tr '\n' ' ' < "$tmp/runtime")(as it should)"
fi
exit $status
