#!/bin/bash
# The install space runs on its own. Installs the build (`cmake --install` with DESTDIR: catkin's
# setup files are relocatable) into a fresh temporary directory, then, in private mount and
# network namespaces (as root: the source tree, the build and devel spaces and the configured
# install prefix are hidden under empty tmpfs mounts, and roscore gets its own loopback), runs with
# only the temporary install's setup.bash sourced in an `env -i` shell:
#   leg_plan             a sequence, to its END reply
#   rviz_panel_plugin    rviz's plugin export names yamabico_leg/LegPanel, its library resolves
#   KinematicSimulator   leg.launch (installed launch, URDF and config) with the simulator plugin,
#                        and leg_cmd, which must see its command TERMINATED
#   JointTopicDriver     leg.launch with the joint topic plugin, and a leg/get service call
# Without the privileges for namespaces it still runs, on a free port, without hiding the trees
# (and says so). Writes a JUnit XML file (one testcase a step) and exits 1 on a failure.
#
#   test_install_space.sh RESULTS.xml BUILD_DIR INSTALL_PREFIX HIDDEN_DIR...
set -uo pipefail
results="$1" build_dir="$2" install_prefix="$3"
shift 3
hidden=("$@")

work=$(mktemp -d /tmp/yamabico_leg_install.XXXXXX)
[ -n "${KEEP_INSTALL_TEST:-}" ] || trap 'rm -rf "$work"' EXIT
prefix="$work/root$install_prefix"
mkdir -p "$work/home" "$work/status" "$work/logs"

step() {  # step NAME STATUS MESSAGE LOG: records one testcase
  echo "$2" >"$work/status/$1"
  printf '%s\n' "$3" >"$work/status/$1.message"
  [ -n "${4:-}" ] && [ -f "$4" ] && cp "$4" "$work/status/$1.log"
}

# 1. Install.
if DESTDIR="$work/root" cmake --install "$build_dir" >"$work/logs/install.log" 2>&1 &&
  [ -f "$prefix/setup.bash" ]; then
  step install ok "installed into $prefix" "$work/logs/install.log"
else
  step install failed "cmake --install $build_dir failed" "$work/logs/install.log"
fi

# 2. The checks, run by a clean shell that sources only the install space.
cat >"$work/checks.sh" <<'CHECKS'
work="$1" prefix="$2" port="$3"
step() {
  echo "$2" >"$work/status/$1"
  printf '%s\n' "$3" >"$work/status/$1.message"
  [ -n "${4:-}" ] && [ -f "$4" ] && cp "$4" "$work/status/$1.log"
}
# shellcheck disable=SC1091
source "$prefix/setup.bash" || { step setup failed "sourcing $prefix/setup.bash failed"; exit 1; }
export ROS_HOSTNAME=localhost ROS_MASTER_URI="http://localhost:$port"
logs="$work/logs"
{
  echo "which leg_plan: $(catkin_find --first-only yamabico_leg leg_plan 2>&1)"
  echo "rospack find yamabico_leg: $(rospack find yamabico_leg 2>&1)"
  env | sort
} >"$logs/environment.log"

# leg_plan on a sequence (no master needed).
if timeout 60 rosrun yamabico_leg leg_plan \
    'gostraight in 0.3 until SSO = 0.5 and stop; spin in 0.5 until DDO = 90 deg and stop' \
    >"$logs/leg_plan.log" 2>&1 &&
  grep -q '"kind":"TERMINATED","command_id":2' "$logs/leg_plan.log" &&
  tail -1 "$logs/leg_plan.log" | grep -q '"kind":"END".*"reason":"done"'; then
  step leg_plan ok "leg_plan: $(grep -c TERMINATED "$logs/leg_plan.log") TERMINATED, then END done" \
    "$logs/leg_plan.log"
else
  step leg_plan failed "leg_plan did not run the sequence to its end" "$logs/leg_plan.log"
fi

# The rviz panel: rviz finds yamabico_leg's plugin description through the package's export, and
# the library it names is installed with every dependency resolved (rviz loads it with pluginlib).
{
  plugin_xml="$(rospack plugins --attrib=plugin rviz 2>&1 | awk '$1 == "yamabico_leg" {print $2}')"
  echo "rospack plugins --attrib=plugin rviz: yamabico_leg -> ${plugin_xml:-(none)}"
  panel_lib="$(sed -n 's/.*<library path="\([^"]*\)".*/\1/p' "$plugin_xml" 2>/dev/null)"
  echo "library: $prefix/$panel_lib.so"
  ldd "$prefix/$panel_lib.so" 2>&1
} >"$logs/rviz_panel.log"
if [ -n "$plugin_xml" ] && [ -f "$plugin_xml" ] && case "$plugin_xml" in "$prefix"/*) true ;; *) false ;; esac &&
  grep -q 'name="yamabico_leg/LegPanel"' "$plugin_xml" && [ -f "$prefix/$panel_lib.so" ] &&
  ! grep -q "not found" "$logs/rviz_panel.log"; then
  step rviz_panel_plugin ok "rviz plugin yamabico_leg/LegPanel: $plugin_xml, $prefix/$panel_lib.so (all dependencies found)" \
    "$logs/rviz_panel.log"
else
  step rviz_panel_plugin failed "the rviz panel plugin is not installed or not found" "$logs/rviz_panel.log"
fi

roscore -p "$port" >"$logs/roscore.log" 2>&1 &
roscore_pid=$!
for _ in $(seq 100); do rosnode list >/dev/null 2>&1 && break; sleep 0.2; done

# Starts leg.launch with DRIVER and waits for leg/get to answer; the reply in $logs/NAME.get.
launch_and_get() {  # NAME DRIVER
  roslaunch --wait yamabico_leg leg.launch "driver:=$2" >"$logs/$1.launch.log" 2>&1 &
  launch_pid=$!
  local deadline=$((SECONDS + 60))
  while [ $SECONDS -lt $deadline ] && kill -0 "$launch_pid" 2>/dev/null; do
    timeout 10 rosservice call /leg/get "variable: 'SS'" >"$logs/$1.get" 2>&1 && return 0
    sleep 0.5
  done
  return 1
}
stop_launch() {
  kill -INT "$launch_pid" 2>/dev/null
  for _ in $(seq 50); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.2; done
  kill -KILL "$launch_pid" 2>/dev/null
  wait "$launch_pid" 2>/dev/null
}

if launch_and_get simulator yamabico_leg/KinematicSimulator &&
  timeout 60 rosrun yamabico_leg leg_cmd --timeout 30 \
    'gostraight in 0.3 until SSO = 0.2 and stop' >"$logs/simulator.leg_cmd.log" 2>&1 &&
  grep -q TERMINATED "$logs/simulator.leg_cmd.log"; then
  step kinematic_simulator_plugin ok \
    "leg_node with yamabico_leg/KinematicSimulator: leg_cmd got $(grep -c . "$logs/simulator.leg_cmd.log") reply lines, the command TERMINATED" \
    "$logs/simulator.leg_cmd.log"
else
  cat "$logs/simulator.get" "$logs/simulator.leg_cmd.log" >>"$logs/simulator.launch.log" 2>/dev/null
  step kinematic_simulator_plugin failed "leg_node with the simulator did not run the command" \
    "$logs/simulator.launch.log"
fi
stop_launch

launch_and_get joint_topic yamabico_leg/JointTopicDriver
# (leg_node's stdout reaches the log when it exits: stop it first.)
stop_launch
if grep -q 'success: True' "$logs/joint_topic.get" &&
  grep -q 'JointTopicDriver: commands on' "$logs/joint_topic.launch.log"; then
  step joint_topic_driver_plugin ok \
    "leg_node with yamabico_leg/JointTopicDriver: leg/get answered ($(tr '\n' ' ' <"$logs/joint_topic.get"))" \
    "$logs/joint_topic.launch.log"
else
  cat "$logs/joint_topic.get" >>"$logs/joint_topic.launch.log" 2>/dev/null
  step joint_topic_driver_plugin failed "leg_node with the joint topic driver did not answer" \
    "$logs/joint_topic.launch.log"
fi
kill -INT "$roscore_pid" 2>/dev/null
wait "$roscore_pid" 2>/dev/null
CHECKS

clean_shell=(env -i "HOME=$work/home" PATH=/usr/bin:/bin LANG=C.UTF-8 bash --noprofile --norc)
if [ -f "$prefix/setup.bash" ]; then
  if [ "$(id -u)" = 0 ] && unshare --mount --net true 2>/dev/null; then
    # Own namespaces: hide the trees, a loopback of its own (roscore's default port is free).
    {
      echo 'set -u'
      echo 'mount --make-rprivate / && ip link set lo up || exit 1'
      for d in "${hidden[@]}"; do
        printf 'if [ -d %q ]; then mount -t tmpfs -o size=1m,mode=0555 none %q || exit 1; fi\n' \
          "$d" "$d"
        printf '[ -z "$(ls -A %q 2>/dev/null)" ] || exit 1\n' "$d"
      done
      printf 'echo ok >%q\n' "$work/status/isolation"
      printf '%q ' "${clean_shell[@]}" "$work/checks.sh" "$work" "$prefix" 11311
      echo
    } >"$work/namespace.sh"
    unshare --mount --net bash "$work/namespace.sh" >"$work/logs/namespace.log" 2>&1
    if [ -f "$work/status/isolation" ]; then
      step isolation ok "own mount and network namespaces; hidden (empty): ${hidden[*]}"
    else
      step isolation failed "hiding the trees in a mount namespace failed" \
        "$work/logs/namespace.log"
    fi
  else
    port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
    "${clean_shell[@]}" "$work/checks.sh" "$work" "$prefix" "$port" >"$work/logs/namespace.log" 2>&1
    echo "install_space: not root or no namespaces: the source and build trees stay visible"
  fi
fi

# 3. The JUnit XML file.
xml_escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g'; }
steps=(install isolation leg_plan rviz_panel_plugin kinematic_simulator_plugin joint_topic_driver_plugin)
[ -f "$work/status/isolation" ] || steps=(install leg_plan rviz_panel_plugin kinematic_simulator_plugin joint_topic_driver_plugin)
failures=0
body=""
for s in "${steps[@]}"; do
  status=$(cat "$work/status/$s" 2>/dev/null || echo "not run")
  message=$(cat "$work/status/$s.message" 2>/dev/null || echo "did not run")
  log=$(tail -c 20000 "$work/status/$s.log" 2>/dev/null)
  body+="  <testcase classname=\"install_space\" name=\"$s\">"$'\n'
  if [ "$status" != ok ]; then
    failures=$((failures + 1))
    body+="    <failure message=\"$(printf '%s' "$message" | xml_escape)\">$(printf '%s' "$log" | xml_escape)</failure>"$'\n'
    echo "install_space: $s: FAILED: $message"
    [ -n "$log" ] && printf '%s\n' "$log" | tail -40 | sed "s/^/  $s| /"
  else
    body+="    <system-out>$(printf '%s\n%s' "$message" "$log" | xml_escape)</system-out>"$'\n'
    echo "install_space: $s: ok: $message"
  fi
  body+="  </testcase>"$'\n'
done
mkdir -p "$(dirname "$results")"
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo "<testsuite name=\"install_space\" tests=\"${#steps[@]}\" failures=\"$failures\" errors=\"0\">"
  printf '%s' "$body"
  echo '</testsuite>'
} >"$results"
[ "$failures" -eq 0 ]
