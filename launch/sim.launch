<!-- The same graph as robot.launch with mailbot_sim in place of the hardware: a virtual Create 2 on
     a pseudo-terminal (create_driver runs unchanged on it), the line sensor's raw readings and
     camera frames with the post's QR code drawn, all in simulated time. -->
<launch>
  <arg name="map" default="$(find mailbot_perception)/maps/analogue.yaml"/>
  <arg name="asl" default="$(find mailbot_agent)/asl/mailbot.asl"/>
  <arg name="start" default="" doc="post the robot starts on (default: the map's first post)"/>
  <arg name="battery" default="0.8" doc="initial charge ratio"/>
  <arg name="rate_factor" default="1.0" doc="sim seconds per wall second"/>
  <arg name="sim_nice" default="10" doc="the simulator's niceness: on a loaded machine the world slows down rather than running on ahead of the robot's nodes (0: as they)"/>
  <arg name="paused" default="false" doc="true: sim time stands at 0 until rosservice call /mailbot_sim/unpause"/>
  <arg name="drain_factor" default="1.0" doc="scales the battery's draw (a quicker battery story)"/>
  <arg name="charge_factor" default="1.0" doc="scales the charging current"/>
  <arg name="line_flicker" default="0.0" doc="probability a line diode reads wrong, per sample"/>
  <arg name="qr_miss" default="0.0" doc="probability a frame with a code in view is unreadable"/>
  <arg name="seed" default="0"/>
  <arg name="hazards" default="[]" doc="obstacles, cliff edges, lifts (YAML list, see mailbot_sim.hazards)"/>
  <arg name="floor_texture" default="true" doc="false: a plain floor, frames compress well (golden bags)"/>
  <arg name="publish_cycles" default="false" doc="the reasoner publishes each cycle's percepts on reasoner/cycles"/>
  <arg name="rviz" default="false"/>
  <arg name="perception" default="latched" doc="latched (each sensor's newest message) or savi (the paper's semantics)"/>
  <arg name="action_feedback" default="false" doc="true: actions complete or fail when the robot says so (use asl/mailbot_feedback.asl)"/>
  <arg name="agent_name" default="0" doc="the reasoner's agent name (the robot's name under the mail service)"/>
  <arg name="web" default="false" doc="true: the mail service too (dispatcher and web server, for this robot: run in namespace agent_name)"/>
  <arg name="web_port" default="8080"/>
  <arg name="db" default="" doc="with web: the dispatcher's request store (default in $ROS_HOME/mailbot_service/)"/>
  <arg name="traffic" default="" doc="the fleet's traffic manager the navigator asks for each edge (/traffic_manager); empty: none"/>
  <arg name="respawn_reasoner" default="false" doc="true under the mail service: a dead reasoner is restarted and re-sent its request"/>
  <!-- Where the sim puts the stable link to its pty, one per master so two sims can share a machine. -->
  <arg name="link_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/sim-' + optenv('ROS_MASTER_URI', 'http://localhost:11311').rstrip('/').rsplit(':', 1)[-1])"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(dirname)/mailbot_core.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="asl" value="$(arg asl)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="action_feedback" value="$(arg action_feedback)"/>
    <arg name="publish_cycles" value="$(arg publish_cycles)"/>
    <arg name="agent_name" value="$(arg agent_name)"/>
    <arg name="traffic" value="$(arg traffic)"/>
    <arg name="respawn_reasoner" value="$(arg respawn_reasoner)"/>
  </include>

  <!-- Owns the world and the clock: everything else is meaningless without it. -->
  <node pkg="mailbot_sim" type="mailbot_sim" name="mailbot_sim" required="true" launch-prefix="nice -n $(arg sim_nice)">
    <param name="map" value="$(arg map)"/>
    <param if="$(eval arg('start') != '')" name="start" value="$(arg start)"/>
    <param name="battery" value="$(arg battery)"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <param name="paused" value="$(arg paused)"/>
    <param name="drain_factor" value="$(arg drain_factor)"/>
    <param name="charge_factor" value="$(arg charge_factor)"/>
    <param name="line_flicker" value="$(arg line_flicker)"/>
    <param name="qr_miss" value="$(arg qr_miss)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="floor_texture" value="$(arg floor_texture)"/>
    <param name="link_dir" value="$(arg link_dir)"/>
    <param name="tf_via_odom" value="true"/>
    <rosparam param="hazards" subst_value="true">$(arg hazards)</rosparam>
  </node>
  <node pkg="create_driver" type="create_driver" name="create_driver" respawn="true">
    <!-- The sim's stable pty link; the driver retries until it exists. -->
    <param name="dev" value="$(arg link_dir)/create2"/>
    <!-- Undocking only backs off the dock, onto the tape: the agent turns round at the dock post with
         the line sensor's feedback (goTo's behind plan), where the driver's odometry turn ended off
         the line and started a search. -->
    <param name="undock_turn" value="0.0"/>
  </node>
  <node pkg="mailbot_perception" type="sensor_node" name="sensor_node" respawn="true">
    <param name="map" value="$(arg map)"/>
    <param name="line_backend" value="topic"/>
    <param name="camera" value="topic"/>
    <!-- set once per launch: a respawned sensor_node goes on from the post it had seen (it writes this) -->
    <param name="resume" value=""/>
  </node>

  <include if="$(arg rviz)" file="$(dirname)/rviz.launch"/>

  <!-- The mail service sits outside the robot's namespace (ns="/"), as in a fleet. -->
  <group if="$(arg web)" ns="/">
    <include file="$(find mailbot_service)/launch/dispatcher.launch">
      <arg name="map" value="$(arg map)"/>
      <arg name="robots" value="[$(arg agent_name)]"/>
      <arg name="db" value="$(arg db)"/>
    </include>
    <include file="$(find mailbot_web)/launch/web.launch">
      <arg name="port" value="$(arg web_port)"/>
    </include>
  </group>
</launch>
