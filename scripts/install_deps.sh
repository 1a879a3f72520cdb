#!/usr/bin/env bash
# Installs the Debian packages listereo needs (scripts/debian-packages.txt), only if some are missing.
#   scripts/install_deps.sh           build, tests, demo
#   scripts/install_deps.sh --bench   also the peers and tools of the benchmarks (debian-packages-bench.txt:
#                                     stereo_image_proc, rviz, Xvfb for the screenshot)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lists=("$here/debian-packages.txt")
[ "${1:-}" = "--bench" ] && lists+=("$here/debian-packages-bench.txt")
mapfile -t pkgs < <(cat "${lists[@]}" | grep -v '^#' | tr ' ' '\n' | grep -v '^$')
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#pkgs[@]} Debian packages present"
  exit 0
fi
echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
