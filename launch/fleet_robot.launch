<!-- One robot of the simulated fleet, in the namespace its includer opens (<group ns="mailbotK">):
     the robot's graph of sim.launch without the simulator, whose one node serves the whole fleet
     (fleet_sim.launch). The agent's name is the namespace's. -->
<launch>
  <arg name="name" doc="the robot's name: its namespace and its agent's name"/>
  <arg name="map"/>
  <arg name="asl"/>
  <arg name="link_dir" doc="the fleet sim's ~link_dir: this robot's pty link is LINK_DIR/NAME/create2"/>
  <arg name="perception" default="latched"/>
  <arg name="traffic" default="false" doc="true: the navigator asks /traffic_manager before each edge"/>

  <include file="$(dirname)/mailbot_core.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="asl" value="$(arg asl)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="agent_name" value="$(arg name)"/>
    <arg name="traffic" value="$(eval '/traffic_manager' if arg('traffic') else '')"/>
    <!-- under the dispatcher: a restarted reasoner is sent its request again -->
    <arg name="respawn_reasoner" value="true"/>
  </include>

  <node pkg="create_driver" type="create_driver" name="create_driver" respawn="true">
    <param name="dev" value="$(arg link_dir)/$(arg name)/create2"/>
    <param name="undock_turn" value="0.0"/>
    <!-- one tf tree for the fleet: each robot's frames under its name; the sim publishes map -> NAME/odom -->
    <param name="odom_frame" value="$(arg name)/odom"/>
    <param name="base_frame" value="$(arg name)/base_footprint"/>
  </node>
  <node pkg="mailbot_perception" type="sensor_node" name="sensor_node" respawn="true">
    <param name="map" value="$(arg map)"/>
    <param name="line_backend" value="topic"/>
    <param name="camera" value="topic"/>
    <!-- set once per launch: a respawned sensor_node goes on from the post it had seen (it writes this) -->
    <param name="resume" value=""/>
  </node>
</launch>
