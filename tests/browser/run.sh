#!/usr/bin/env bash
# ctest's viewer_browser: the page of `meshemd view` in Debian's headless Chromium, driven by
# playwright-core (viewer/node_modules). Exit 77 (ctest: skipped) only where node, Chromium or
# the npm packages are missing, saying which. Usage: run.sh DATA_DIR TMP_DIR (MESHEMD: the tool)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
viewer=$(cd "$here/../../viewer" && pwd)
skip() { echo "viewer_browser: SKIPPED: $*"; exit 77; }
command -v node >/dev/null || skip "node is not installed (Debian package nodejs)"
[ -x /usr/bin/chromium ] || skip "/usr/bin/chromium is not installed (Debian package chromium; scripts/setup.sh installs it)"
for m in playwright-core three; do
  [ -d "$viewer/node_modules/$m" ] || skip "$viewer/node_modules/$m is missing (scripts/setup.sh runs npm ci in viewer/)"
done
exec node "$here/viewer.test.mjs" "$@"
