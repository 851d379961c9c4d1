# Source this file (bash/zsh) for an interactive shell on the workspace:
#   source scripts/env.sh
# It activates .venv, overlays install/ and keeps DDS discovery on this machine, quick (Fast
# DDS's announcements every 0.25 s), unless the caller chose otherwise. Run
# scripts/bootstrap first (scripts/test and scripts/hexapod do).
_hexapod_root="$(cd "$(dirname "${BASH_SOURCE[0]:-${(%):-%x}}")/.." && pwd)"
_hexapod_venv="${HEXAPOD_VENV:-$_hexapod_root/.venv}"
if [ ! -f "$_hexapod_venv/bin/activate" ] || [ ! -f "$_hexapod_root/install/setup.sh" ]; then
  echo "hexapod: workspace not bootstrapped; run $_hexapod_root/scripts/bootstrap" >&2
  return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
. "$_hexapod_venv/bin/activate"
if [ "${ROS_DISTRO:-}" != "jazzy" ]; then
  # ROS 2 from the PyPI wheels: the venv prefix is the underlay.
  export AMENT_PREFIX_PATH="$_hexapod_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$_hexapod_venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
fi
export COLCON_CURRENT_PREFIX="$_hexapod_root/install"
# shellcheck disable=SC1091
. "$_hexapod_root/install/setup.sh"
unset COLCON_CURRENT_PREFIX
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# Fast DDS's announcements and heartbeats quicker (the profile says why; the path is
# ros_interface.fastdds_profiles', for the processes a shell starts itself)
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$_hexapod_root/install/hexapod_interface/share/hexapod_interface/config/fastdds_profiles.xml}"
export HEXAPOD_ROOT="$_hexapod_root"
unset _hexapod_root _hexapod_venv
