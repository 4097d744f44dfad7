<?xml version="1.0"?>
<!-- A Yamabico-like two-wheel differential-drive base (plain URDF, no xacro): the two drive wheels
     on continuous joints 0.36 m apart (the tread of config/default.yaml), wheel radius 0.05 m
     (their collision cylinders), a passive caster at the back. leg_node reads the tread and the
     wheel radius from here when ~tread / ~wheel_radius are not set. -->
<robot name="yamabico">
  <material name="body"><color rgba="0.85 0.85 0.80 1"/></material>
  <material name="top"><color rgba="0.20 0.35 0.70 1"/></material>
  <material name="tyre"><color rgba="0.10 0.10 0.10 1"/></material>
  <material name="hub"><color rgba="0.75 0.15 0.10 1"/></material>

  <link name="base_link"/>

  <!-- The body, raised so that the wheel axle (z = wheel radius) is at its lower part. -->
  <joint name="base_to_body" type="fixed">
    <parent link="base_link"/>
    <child link="body"/>
    <origin xyz="-0.05 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="body">
    <visual>
      <geometry><box size="0.40 0.28 0.14"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.06"/></geometry>
      <material name="top"/>
    </visual>
    <collision>
      <geometry><box size="0.40 0.28 0.14"/></geometry>
    </collision>
    <inertial>
      <mass value="8.0"/>
      <inertia ixx="0.065" ixy="0" ixz="0" iyy="0.12" iyz="0" izz="0.16"/>
    </inertial>
  </link>

  <!-- Drive wheels: axis +y, so a positive joint velocity rolls the robot forward (x). -->
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.18 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
      <material name="tyre"/>
    </visual>
    <visual>
      <origin xyz="0.025 0.016 0" rpy="1.5707963267948966 0 0"/>
      <geometry><box size="0.04 0.01 0.002"/></geometry>
      <material name="hub"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
    </collision>
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.18 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
      <material name="tyre"/>
    </visual>
    <visual>
      <origin xyz="0.025 -0.016 0" rpy="1.5707963267948966 0 0"/>
      <geometry><box size="0.04 0.01 0.002"/></geometry>
      <material name="hub"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
    </collision>
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <!-- Passive caster at the back (a fixed sphere: kinematics do not need its swivel). -->
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="-0.22 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="caster">
    <visual>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="tyre"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.00003" ixy="0" ixz="0" iyy="0.00003" iyz="0" izz="0.00003"/>
    </inertial>
  </link>
</robot>
