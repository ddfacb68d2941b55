#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (GCC): a build of
# the library, the tool and the tests in build-asan/ (RelWithDebInfo, -fsanitize=address,undefined,
# every UB finding fatal), then ctest there. The Python tests are left out: Debian's python3 is
# not built with ASan, and a sanitized module only loads with libasan preloaded. About 15-25
# minutes on two cores (most of it the build). Usage: bash scripts/sanitize.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build-asan}
bash "$root/scripts/setup.sh"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMESHEMD_BUILD_PYTHON=OFF \
  -DMESHEMD_BUILD_BENCHMARKS=OFF -DMESHEMD_BUILD_EXAMPLES=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$dir" -j 2
cd "$dir"
# Leaks are checked (LeakSanitizer), with the suppressions of libraries we do not own.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
start=$(date +%s)
ctest --output-on-failure -j 2 -E '^(python_tests|install_and_find_package|format_check)$'
echo "sanitize: every test passed under ASan + UBSan in $(( $(date +%s) - start )) s ($(date -u +%Y-%m-%dT%H:%MZ), $(git -C "$root" rev-parse --short HEAD))"
