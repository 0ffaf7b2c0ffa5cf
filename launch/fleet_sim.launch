<!-- The mail service's fleet on the simulator: one mailbot_sim node for the whole world (one /clock,
     one virtual Create 2 per robot), each robot's graph in <group ns="mailbotK"> with agent name
     mailbotK, and the dispatcher (respawned) with the fleet.

     roslaunch launch/fleet_sim.launch robots:=3 rate_factor:=3
     roslaunch launch/fleet_sim.launch robots:=2 starts:="[t00, t46]" batteries:="[0.9, 0.5]" -->
<launch>
  <arg name="robots" default="3" doc="how many robots: 1, 2 or 3 (mailbot1..N)"/>
  <arg name="map" default="$(find mailbot_perception)/maps/tunnels.yaml"/>
  <arg name="asl" default="$(find mailbot_agent)/asl/mailbot.asl"/>
  <arg name="starts" default="[]" doc="robot k's start post (default: the map's docks, then other posts)"/>
  <arg name="batteries" default="[]" doc="robot k's initial charge ratio (default: battery)"/>
  <arg name="battery" default="0.9"/>
  <arg name="rate_factor" default="1.0" doc="sim seconds per wall second"/>
  <arg name="sim_nice" default="10" doc="the simulator's niceness: on a loaded machine the world slows down rather than running on ahead of the robot's nodes (0: as they)"/>
  <arg name="paused" default="false" doc="true: sim time stands at 0 until rosservice call /mailbot_sim/unpause"/>
  <arg name="seed" default="0"/>
  <arg name="floor_texture" default="true"/>
  <arg name="perception" default="latched"/>
  <arg name="db" default="" doc="the dispatcher's request store (default: $ROS_HOME/mailbot_service/requests.db)"/>
  <arg name="robot_timeout" default="60.0"/>
  <!-- the simulated Create 2 uses about 0.0025 of a charge per metre (x2 margin here); the dispatcher's
       default, 0.02, is the Figure 6 rig's, which on the tunnels map sends every robot to charge -->
  <arg name="drain_per_cost" default="0.005"/>
  <arg name="charge_factor" default="1.0" doc="scales the charging current"/>
  <arg name="dispatcher" default="true" doc="false: the robots and the sim only"/>
  <arg name="traffic" default="true"
       doc="false: no traffic manager, the navigators drive onto any edge (robots may collide)"/>
  <arg name="web" default="false" doc="true: mailbot_web's server too (launch/fleet.launch)"/>
  <arg name="web_port" default="8080"/>
  <arg name="link_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/fleet-' + optenv('ROS_MASTER_URI', 'http://localhost:11311').rstrip('/').rsplit(':', 1)[-1])"/>
  <!-- roslaunch has no loop: the fleet's names, for the dispatcher, by count -->
  <arg if="$(eval int(arg('robots')) == 1)" name="fleet" value="[mailbot1]"/>
  <arg if="$(eval int(arg('robots')) == 2)" name="fleet" value="[mailbot1, mailbot2]"/>
  <arg if="$(eval int(arg('robots')) == 3)" name="fleet" value="[mailbot1, mailbot2, mailbot3]"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="mailbot_sim" type="mailbot_sim" name="mailbot_sim" required="true" launch-prefix="nice -n $(arg sim_nice)">
    <param name="map" value="$(arg map)"/>
    <param name="robots" value="$(arg robots)" type="int"/>
    <rosparam param="starts" subst_value="true">$(arg starts)</rosparam>
    <rosparam param="batteries" subst_value="true">$(arg batteries)</rosparam>
    <param name="battery" value="$(arg battery)"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <param name="paused" value="$(arg paused)"/>
    <param name="charge_factor" value="$(arg charge_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="floor_texture" value="$(arg floor_texture)"/>
    <param name="link_dir" value="$(arg link_dir)"/>
  </node>

  <group ns="mailbot1">
    <include file="$(dirname)/fleet_robot.launch">
      <arg name="name" value="mailbot1"/>
      <arg name="map" value="$(arg map)"/>
      <arg name="asl" value="$(arg asl)"/>
      <arg name="link_dir" value="$(arg link_dir)"/>
      <arg name="perception" value="$(arg perception)"/>
      <arg name="traffic" value="$(arg traffic)"/>
    </include>
  </group>
  <group ns="mailbot2" if="$(eval int(arg('robots')) >= 2)">
    <include file="$(dirname)/fleet_robot.launch">
      <arg name="name" value="mailbot2"/>
      <arg name="map" value="$(arg map)"/>
      <arg name="asl" value="$(arg asl)"/>
      <arg name="link_dir" value="$(arg link_dir)"/>
      <arg name="perception" value="$(arg perception)"/>
      <arg name="traffic" value="$(arg traffic)"/>
    </include>
  </group>
  <group ns="mailbot3" if="$(eval int(arg('robots')) >= 3)">
    <include file="$(dirname)/fleet_robot.launch">
      <arg name="name" value="mailbot3"/>
      <arg name="map" value="$(arg map)"/>
      <arg name="asl" value="$(arg asl)"/>
      <arg name="link_dir" value="$(arg link_dir)"/>
      <arg name="perception" value="$(arg perception)"/>
      <arg name="traffic" value="$(arg traffic)"/>
    </include>
  </group>

  <!-- the server side, as on real robots: dispatcher, traffic manager, web server -->
  <include file="$(dirname)/fleet.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="robots" value="$(arg fleet)"/>
    <arg name="db" value="$(arg db)"/>
    <arg name="robot_timeout" value="$(arg robot_timeout)"/>
    <arg name="drain_per_cost" value="$(arg drain_per_cost)"/>
    <arg name="dispatcher" value="$(arg dispatcher)"/>
    <arg name="traffic" value="$(arg traffic)"/>
    <arg name="web" value="$(arg web)"/>
    <arg name="web_port" value="$(arg web_port)"/>
  </include>
</launch>
