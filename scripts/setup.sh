#!/usr/bin/env bash
# Installs what meshemd needs from Debian's packages (only what is missing) and unpacks the
# test meshes of CGAL's data set (package libcgal-dev libcgal-demo) into data/cgal/meshes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
packages=(g++ cmake ninja-build pkg-config
          libeigen3-dev libsuitesparse-dev libmetis-dev libopenblas-dev libopenmesh-dev
          libcli11-dev nlohmann-json3-dev clang-format pybind11-dev python3-dev python3-numpy python3-pytest python3-meshio libgtest-dev libbenchmark-dev libstb-dev libcgal-dev libcgal-demo
          libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core)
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
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if [ ! -f "$root/data/cgal/meshes/fandisk.off" ]; then
  tarball=$(dpkg -L libcgal-demo | grep '/data.tar.gz$' | head -n 1)
  [ -n "$tarball" ] || { echo "setup: libcgal-demo has no data.tar.gz" >&2; exit 1; }
  mkdir -p "$root/data/cgal"
  tar xzf "$tarball" -C "$root/data/cgal" --strip-components=1 data/meshes
  echo "setup: CGAL meshes in data/cgal/meshes ($(ls "$root/data/cgal/meshes" | wc -l) files)"
fi
