# Environment for building, running and testing tbnpb on Debian 12. Sourced by setup, demo,
# test and bench; source it yourself to run nodes by hand:  . launch_scripts/env.sh
#
# Fixes what bites on these machines (docs/USAGE.md): a pyenv python3 first on PATH, ROS
# state written into $HOME, and (for the project's own single-host scripts) ROS listening
# beyond this host.

TBNPB_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export TBNPB_ROOT
export TBNPB_BUILD="$TBNPB_ROOT/build"
export TBNPB_DEVEL="$TBNPB_ROOT/devel"
export TBNPB_RESULTS="${TBNPB_RESULTS:-$TBNPB_ROOT/results}"

# Debian's python3 (the one with rospy, catkin_pkg, numpy) before any pyenv/venv shim.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export PYTHON_EXECUTABLE=/usr/bin/python3
unset PYTHONHOME

# ROS writes its logs and state into the build tree.
export ROS_HOME="${ROS_HOME:-$TBNPB_BUILD/ros_home}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROS_HOME/log}"
# The project's own scripts that run a whole graph on this host (test, demo, train_models,
# experiments_all, bench, timing_tests) set TBNPB_LOOPBACK=1 before sourcing this file: their
# masters and nodes then listen on loopback only. Sourced by hand (a robot's graph spans
# machines), ROS_IP, ROS_HOSTNAME and ROS_MASTER_URI stay as you set them.
if [ "${TBNPB_LOOPBACK:-0}" = 1 ]; then
  export ROS_IP="${ROS_IP:-127.0.0.1}"
  export ROS_MASTER_URI="${ROS_MASTER_URI:-http://127.0.0.1:11311}"
  unset ROS_HOSTNAME
fi
export ROS_PYTHON_VERSION=3
mkdir -p "$ROS_LOG_DIR" 2>/dev/null || true

# Matplotlib never needs a display here (plots are written to files).
export MPLBACKEND=Agg
export MPLCONFIGDIR="$TBNPB_BUILD/mplconfig"

if [ -f "$TBNPB_DEVEL/setup.bash" ]; then
  # catkin's setup scripts read unset variables: source them without `set -u`.
  case $- in *u*) _tbnpb_nounset=1; set +u ;; *) _tbnpb_nounset=0 ;; esac
  # shellcheck disable=SC1091
  . "$TBNPB_DEVEL/setup.bash"
  [ "$_tbnpb_nounset" = 1 ] && set -u
  unset _tbnpb_nounset
fi
