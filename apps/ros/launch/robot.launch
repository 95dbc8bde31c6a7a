<!-- rftaxis_ros on a real robot (docs/ros.md, "Run it on a robot"):
       roslaunch rftaxis_ros robot.launch scenario:=/path/my_taxis.yaml \
           target_macs:=aa:bb:cc:dd:ee:ff sensor_launch:=/path/wifi_sensor.launch base_launch:=/path/base.launch
     The sensor node (wifi_sensor: RssiMulti on `rssi`) and the base (odometry on `odom`, velocity
     commands on `cmd_vel`, or a move_base action server) come from the lab's own launch files;
     leave sensor_launch / base_launch empty when they are started elsewhere. With interface:=wlan0mon
     rftaxis_ros reads radiotap from that monitor interface itself and needs no sensor node. -->
<launch>
  <arg name="scenario"/>                      <!-- taxis, objective, robot (and radio) sections -->
  <arg name="target_macs"/>                   <!-- "mac0,mac1,...": the i-th is the scenario's node i -->
  <arg name="sensor_launch" default=""/>
  <arg name="base_launch" default=""/>
  <arg name="interface" default=""/>          <!-- a monitor interface instead of the rssi topic -->
  <arg name="drive" default="cmd_vel"/>       <!-- cmd_vel, or move_base for fdsa/spsa/rdsa/chemotaxis -->
  <arg name="max_speed_mps" default="0.3"/>
  <arg name="max_turn_rate_radps" default="1.0"/>
  <arg name="holonomic" default="false"/>
  <arg name="control_rate_hz" default="20"/>
  <arg name="rssi_topic" default="rssi"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="readings_log" default=""/>

  <include if="$(eval arg('sensor_launch') != '')" file="$(arg sensor_launch)"/>
  <include if="$(eval arg('base_launch') != '')" file="$(arg base_launch)"/>

  <node pkg="rftaxis_ros" type="rftaxis_ros" name="rftaxis_ros" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="target_macs" value="$(arg target_macs)"/>
    <param name="interface" value="$(arg interface)"/>
    <param name="drive" value="$(arg drive)"/>
    <param name="max_speed_mps" value="$(arg max_speed_mps)"/>
    <param name="max_turn_rate_radps" value="$(arg max_turn_rate_radps)"/>
    <param name="holonomic" value="$(arg holonomic)"/>
    <param name="control_rate_hz" value="$(arg control_rate_hz)"/>
    <param name="readings_log" value="$(arg readings_log)"/>
    <remap from="rssi" to="$(arg rssi_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
  </node>
</launch>
