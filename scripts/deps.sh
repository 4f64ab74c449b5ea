#!/usr/bin/env bash
# Installs the Debian packages plc needs, only those missing. No prompts. (Open MPI is
# optional for the build; installed here, plc and its tests use it.)
set -euo pipefail
PKGS=(cmake g++ make ninja-build pkg-config libembree-dev libtbb-dev libopenexr-dev libstb-dev
      libtinyobjloader-dev nlohmann-json3-dev libcli11-dev libfmt-dev libpugixml-dev libtinygltf-dev
      libassimp-dev zlib1g-dev libdraco-dev libmeshoptimizer-dev libgtest-dev libbenchmark-dev libopenmpi-dev openmpi-bin)
# --plot: also what tools/plot_convergence.py needs (Debian's matplotlib for /usr/bin/python3).
if [ "${1:-}" = "--plot" ]; then PKGS+=(python3 python3-matplotlib); fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "deps: done"
