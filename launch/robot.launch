<!-- The real robot: Create 2 on its serial port, line sensor on the Pi's GPIO, USB camera. -->
<launch>
  <arg name="map" default="$(find mailbot_perception)/maps/analogue.yaml"/>
  <arg name="asl" default="$(find mailbot_agent)/asl/mailbot.asl"/>
  <arg name="dev" default="/dev/ttyUSB0" doc="the Create 2's serial port"/>
  <arg name="camera_device" default="0" doc="V4L2 device number or path"/>
  <arg name="gpio_pins" default="[17, 27, 22]" doc="BCM pins of the left, centre, right line diodes"/>
  <arg name="rviz" default="false"/>
  <arg name="perception" default="latched" doc="latched (each sensor's newest message) or savi (the paper's semantics)"/>
  <arg name="action_feedback" default="false" doc="true: actions complete or fail when the robot says so (use asl/mailbot_feedback.asl)"/>

  <include file="$(dirname)/mailbot_core.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="asl" value="$(arg asl)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="action_feedback" value="$(arg action_feedback)"/>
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

  <include if="$(arg rviz)" file="$(dirname)/rviz.launch"/>
</launch>
