#!/usr/bin/env bash
# Builds listereo in its own catkin workspace .ws/ (git-ignored) with catkin_make.
# .ws/src/listereo mirrors this repository by one symlink per top-level entry (not one link to
# the root: the root holds .ws, and rosrun's `find -L` would loop). Result: .ws/devel
# (source .ws/devel/setup.bash for rosrun).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ws="${LISTEREO_WS:-$root/.ws}"  # another folder (e.g. .ws_net) for a second, independent build
# A pyenv/conda python3 ahead of /usr/bin breaks catkin (no catkin_pkg): use the system one.
export PATH="/usr/bin:/bin:$PATH"
mkdir -p "$ws/src/listereo"
find "$ws/src/listereo" -maxdepth 1 -type l -delete
for entry in "$root"/* "$root"/.ci; do
  case "$(basename "$entry")" in .ws*|out) ;; *) ln -s "$entry" "$ws/src/listereo/" ;; esac
done
cd "$ws"
jobs=${LISTEREO_JOBS:-$(nproc)}
# ccache, where installed, shares objects between clones and worktrees side by side (paths below
# the folder above the clone are hashed relative, so the same source in another clone is a hit).
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$root")}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
catkin_make -j"$jobs" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "$@"
