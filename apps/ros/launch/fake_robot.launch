<!-- rftaxis_ros on the simulated robot, no hardware (docs/ros.md, "Run it with no robot"):
       roslaunch rftaxis_ros fake_robot.launch [episode:=3] [time_scale:=5]
     Simulated time (/use_sim_time) runs time_scale times faster than the wall clock. The fake
     robot's ground truth is on /rftaxis_fake_robot/ground_truth, which rftaxis_ros never reads. -->
<launch>
  <arg name="scenario" default="$(find rftaxis_ros)/scenarios/office.yaml"/>
  <arg name="seed" default="0"/>              <!-- 0: the scenario's seed -->
  <arg name="episode" default="0"/>           <!-- the world: episode k of `rftaxis simulate` -->
  <arg name="time_scale" default="1"/>
  <arg name="target_macs" default="02:00:00:00:00:00"/>  <!-- the fake robot's node 0 -->
  <arg name="control_rate_hz" default="20"/>
  <arg name="holonomic" default="false"/>
  <arg name="drive" default="cmd_vel"/>        <!-- or move_base: goals to a move_base action server -->
  <arg name="exit_when_done" default="false"/>
  <arg name="readings_log" default=""/>
  <arg name="wait_for_subscribers" default="1"/>  <!-- subscribers of rssi before the clock starts -->
  <!-- The simulated clock waits for cmd_vel when it runs this far ahead of the last one (a
       control period of 0.05 s and 1.5 steps of 0.02 s): a controller short of CPU sees the same run, only slower. 0: off. -->
  <arg name="lockstep_s" default="0.08"/>
  <!-- Where the fake robot publishes (a test puts a relay between it and rftaxis_ros). -->
  <arg name="fake_rssi" default="rssi"/>
  <arg name="fake_odom" default="odom"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="rftaxis_ros" type="rftaxis_fake_robot" name="rftaxis_fake_robot" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="episode" value="$(arg episode)"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <param name="holonomic" value="$(arg holonomic)"/>
    <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    <param name="lockstep_s" value="$(arg lockstep_s)"/>
    <remap from="rssi" to="$(arg fake_rssi)"/>
    <remap from="odom" to="$(arg fake_odom)"/>
  </node>

  <node pkg="rftaxis_ros" type="rftaxis_ros" name="rftaxis_ros" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="target_macs" value="$(arg target_macs)"/>
    <param name="control_rate_hz" value="$(arg control_rate_hz)"/>
    <param name="holonomic" value="$(arg holonomic)"/>
    <param name="drive" value="$(arg drive)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
    <param name="readings_log" value="$(arg readings_log)"/>
  </node>
</launch>
