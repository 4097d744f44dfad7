# Sourced by the scripts: Debian's python first on PATH (catkin and pluginlib run python3 from
# PATH), the workspace location, and a ROS host name that needs no DNS.
REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${YAMABICO_WS:-$REPO_ROOT/.ws}"
export PATH="/usr/bin:/bin:$PATH"
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
JOBS="${JOBS:-$(nproc)}"
