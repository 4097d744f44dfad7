<?xml version="1.0"?>
<!-- The ROS demo: the simulator, the goal planner leg_planner (planner:=true), rviz (rviz:=true)
     and a demo brain that sends the paper's section 2.3 sequences (config/sequences/*.leg) one
     after another through leg/execute, then the goal poses `goals` ("x y yaw_deg; ...", odom) to
     leg_planner's move_base action, prints the replies, writes figures of what it saw on
     leg/status into `output_dir`, and exits; the launch ends with it.
       roslaunch yamabico_leg demo.launch rviz:=true -->
<launch>
  <arg name="rviz" default="false"/>
  <arg name="fast" default="false"/>
  <arg name="realtime_factor" default="1.0"/>
  <arg name="output_dir" default=""/>
  <arg name="sequences" default="moving_straight_1 moving_straight_2 changing_direction modifying_direction changing_lane fig5 and_stop_signals"/>
  <arg name="pause" default="1.0"/>
  <arg name="linger" default="0.0"/>
  <arg name="planner" default="true"/>
  <arg name="goals" default="1.0 1.0 90; 0 0 0"/>

  <include file="$(find yamabico_leg)/launch/sim.launch">
    <arg name="fast" value="$(arg fast)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <include if="$(arg planner)" file="$(find yamabico_leg)/launch/planner.launch"/>
  <node pkg="yamabico_leg" type="demo_brain.py" name="demo_brain" output="screen" required="true">
    <param name="sequence_dir" value="$(find yamabico_leg)/config/sequences"/>
    <param name="sequences" value="$(arg sequences)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="pause" value="$(arg pause)"/>
    <param name="linger" value="$(arg linger)"/>
    <param name="goals" value="$(arg goals)" if="$(arg planner)"/>
  </node>
</launch>
