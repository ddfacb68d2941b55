#!/usr/bin/env bash
# Installs what meshemd needs from Debian's packages (only what is missing), unpacks the
# test meshes of CGAL's data set (package libcgal-dev libcgal-demo) into data/cgal/meshes, and
# installs the viewer's npm packages (three.js, playwright-core) into viewer/node_modules.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
packages=(g++ cmake ninja-build pkg-config
          libeigen3-dev libsuitesparse-dev libmetis-dev libopenblas-dev libopenmesh-dev
          libcli11-dev nlohmann-json3-dev clang-format pybind11-dev python3-dev python3-numpy python3-pytest python3-meshio libgtest-dev libbenchmark-dev libstb-dev libcgal-dev libcgal-demo
          libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
          libcpp-httplib-dev nodejs)  # meshemd view
command -v npm >/dev/null || packages+=(npm)  # nodesource's nodejs brings its own npm
packages+=("$@")  # extra packages a script needs (fuzz.sh: clang and libFuzzer)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  updated=1
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# Chromium for the viewer's browser tests: where it cannot be installed those tests are skipped,
# saying so, and the rest of the setup goes on.
if ! dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q "install ok installed"; then
  echo "setup: installing chromium (the viewer's browser tests)"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  [ -n "${updated:-}" ] || $sudo_cmd apt-get update -qq || true
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends chromium >/dev/null ||
    echo "setup: warning: chromium could not be installed: the browser tests (viewer_browser) will be skipped" >&2
fi
if [ ! -f "$root/data/cgal/meshes/fandisk.off" ]; then
  tarball=$(dpkg -L libcgal-demo | grep '/data.tar.gz$' | head -n 1)
  [ -n "$tarball" ] || { echo "setup: libcgal-demo has no data.tar.gz" >&2; exit 1; }
  mkdir -p "$root/data/cgal"
  tar xzf "$tarball" -C "$root/data/cgal" --strip-components=1 data/meshes
  echo "setup: CGAL meshes in data/cgal/meshes ($(ls "$root/data/cgal/meshes" | wc -l) files)"
fi
# The viewer's page and browser tests (viewer/package-lock.json): npm ci again only when the
# lock file changed since the last install (its hash kept in node_modules).
lock="$root/viewer/package-lock.json" stamp="$root/viewer/node_modules/.meshemd-lock.sha256"
want=$(sha256sum "$lock" | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "setup: npm ci in viewer/ (three, playwright-core)"
  (cd "$root/viewer" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  echo "$want" > "$stamp"
fi
