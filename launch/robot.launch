<!-- The real robot: Create 2 on its serial port, line sensor on the Pi's GPIO, USB camera.
     One robot alone: `roslaunch launch/robot.launch`. In a fleet (a server runs fleet.launch and the
     master; README, Deployment): `roslaunch launch/robot.launch robot:=mailbot2` on the robot, with
     ROS_MASTER_URI naming the server and ROS_IP this robot's address: its graph runs in /mailbot2,
     its agent is named mailbot2 and its navigator asks /traffic_manager for each edge. -->
<launch>
  <arg name="robot" default="" doc="the robot's name in a fleet: its namespace and agent name; empty: one robot alone"/>
  <arg name="map" default="$(find mailbot_perception)/maps/analogue.yaml"/>
  <arg name="asl" default="$(find mailbot_agent)/asl/mailbot.asl"/>
  <arg name="dev" default="/dev/ttyUSB0" doc="the Create 2's serial port"/>
  <arg name="camera_device" default="0" doc="V4L2 device number or path"/>
  <arg name="gpio_pins" default="[17, 27, 22]" doc="BCM pins of the left, centre, right line diodes"/>
  <arg name="rviz" default="false"/>
  <arg name="perception" default="latched" doc="latched (each sensor's newest message) or savi (the paper's semantics)"/>
  <arg name="action_feedback" default="false" doc="true: actions complete or fail when the robot says so (use asl/mailbot_feedback.asl)"/>
  <arg name="traffic" default="$(eval '/traffic_manager' if arg('robot') else '')"
       doc="the fleet's traffic manager (in a fleet: /traffic_manager); empty: no traffic management"/>
  <arg name="respawn_reasoner" default="$(eval bool(arg('robot')))"
       doc="in a fleet true: the dispatcher re-sends a restarted reasoner its request"/>

  <!-- the robot's graph (not indented, to keep this file's history readable); no robot name: the
       root namespace, as before fleets (roslaunch refuses an empty ns) -->
  <group ns="$(eval arg('robot') or '/')">
  <include file="$(dirname)/mailbot_core.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="asl" value="$(arg asl)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="action_feedback" value="$(arg action_feedback)"/>
    <arg name="agent_name" value="$(eval arg('robot') or '0')"/>
    <arg name="traffic" value="$(arg traffic)"/>
    <arg name="respawn_reasoner" value="$(arg respawn_reasoner)"/>
    <!-- its create_driver turns the robot round after backing off (undock_turn): no U-turn to wait for -->
    <arg name="undock_backoff_time" value="0.0"/>
  </include>

  <node pkg="create_driver" type="create_driver" name="create_driver" respawn="true">
    <param name="dev" value="$(arg dev)"/>
    <param name="undock_turn" value="3.14159"/>
  </node>
  <node pkg="mailbot_perception" type="sensor_node" name="sensor_node" respawn="true">
    <param name="map" value="$(arg map)"/>
    <param name="line_backend" value="gpio"/>
    <rosparam param="gpio_pins" subst_value="true">$(arg gpio_pins)</rosparam>
    <param name="camera" value="v4l2"/>
    <param name="device" value="$(arg camera_device)"/>
    <!-- set once per launch: a respawned sensor_node goes on from the post it had seen (it writes this) -->
    <param name="resume" value=""/>
  </node>
  </group>

  <include if="$(arg rviz)" file="$(dirname)/rviz.launch"/>
</launch>
