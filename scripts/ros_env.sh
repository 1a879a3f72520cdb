# Sourced by the scripts that run ROS nodes (demo.sh, bench_node.sh, rviz_screenshot.sh):
#   source "$(dirname "$0")/ros_env.sh" PORT
# sets root (the repository) and ws (the catkin workspace), sources the workspace, and points ROS
# at a private master on 127.0.0.1:PORT and a log folder in the workspace: never the user's
# running ROS system or ~/.ros. start_roscore LOG starts that master (its pid in $core).
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws="${LISTEREO_WS:-$root/.ws}"
export PATH="/usr/bin:/bin:$PATH"  # Debian's python3 for the ROS tools, not a pyenv or conda one
set +u
source "$ws/devel/setup.bash"
set -u
export ROS_HOME="$ws/ros_home" ROS_LOG_DIR="$ws/ros_home/log"
export ROS_MASTER_URI="http://127.0.0.1:$1" ROS_IP=127.0.0.1

start_roscore() {  # log file
  roscore -p "${ROS_MASTER_URI##*:}" >"$1" 2>&1 &
  core=$!
  for _ in $(seq 50); do rostopic list >/dev/null 2>&1 && return; sleep 0.2; done
  echo "$(basename "$0"): roscore on $ROS_MASTER_URI did not come up, see $1" >&2
  return 1
}

# Waits for the budgeted run `pid` (under `timeout -s INT`) and fails unless it ended by itself (0) or
# at its budget (124, timeout's status, after the trainer saved at the SIGINT): a crash, a refused
# option or a failed save is not hidden. `what` and `log` name the run in the message.
wait_budgeted() {  # pid what log
  local rc=0
  wait "$1" || rc=$?
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ]; then
    echo "$(basename "$0"): $2 failed (exit $rc), see $3:" >&2
    tail -n 5 "$3" >&2
    return "$rc"
  fi
}
