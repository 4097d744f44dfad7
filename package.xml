<?xml version="1.0"?>
<package format="2">
  <name>yamabico_leg</name>
  <version>0.1.0</version>
  <description>
    The leg subsystem of Iijima, Kanayama and Yuta's "A Locomotion Control System for Mobile
    Robots" (Yamabico 3.1) for a two-wheel differential-drive robot: a command language and FIFO,
    uniform-acceleration transients (trochoid paths), leg status and odometry, exact terminating
    conditions and interval signals, behind a roscpp node.
  </description>
  <maintainer email="dev@yamabico-leg.local">yamabico_leg developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>eigen</depend>
  <depend>yaml-cpp</depend>

  <test_depend>rosunit</test_depend>
</package>
