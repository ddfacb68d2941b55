#!/usr/bin/env bash
# Installs the peers we compare with, if missing: MeshDenoiser (meshsdfilter-tools),
# OpenMesh-Smoothing (libopenmesh-apps) and MeshLab's meshlabserver (meshlab, run headless under
# xvfb-run), from Debian's packages.
set -euo pipefail
for p in meshsdfilter-tools libopenmesh-apps meshlab xvfb xauth; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
    sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "$p" >/dev/null; }
done
