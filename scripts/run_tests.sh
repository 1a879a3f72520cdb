#!/usr/bin/env bash
# Builds the test executables and runs the whole suite with ctest; exits non-zero on any failure
# (catkin_make run_tests would exit 0 even when tests fail).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
export PATH="/usr/bin:/bin:$PATH"
ws="${LISTEREO_WS:-$root/.ws}"
# all: the install-space check installs every target.
"$root/scripts/build.sh" all tests
# rostests need a ROS environment and a private log/home folder, never the user's ~/.ros.
set +u
source "$ws/devel/setup.bash"
set -u
export ROS_HOME="$ws/ros_home" ROS_LOG_DIR="$ws/ros_home/log"
cd "$ws/build"
ctest --output-on-failure --timeout 900 "$@"
