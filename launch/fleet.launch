<!-- The mail service's server side of a fleet: the dispatcher (respawned; it reloads its store) and
     the traffic manager that every robot's navigator asks for each single-lane edge. Run it on the
     server, beside the master (roscore); each robot joins with
     `roslaunch launch/robot.launch robot:=mailbot2` on its own computer (README, Deployment).
     To start the robots from here instead, see launch/fleet_machines.launch (<machine> tags). -->
<launch>
  <arg name="map" default="$(find mailbot_perception)/maps/analogue.yaml"/>
  <arg name="robots" default="[mailbot1, mailbot2]" doc="the fleet, a YAML list of robot (namespace and agent) names"/>
  <arg name="db" default="" doc="the request store (default: $ROS_HOME/mailbot_service/requests.db)"/>
  <arg name="robot_timeout" default="60.0"/>
  <arg name="drain_per_cost" default="0.02" doc="charge ratio a robot uses per unit of A* cost (the battery check)"/>
  <arg name="dispatcher" default="true" doc="false: the traffic manager (and web) only"/>
  <arg name="traffic" default="true" doc="false: no traffic manager (the robots' navigators must not ask for one)"/>
  <arg name="web" default="false" doc="true: mailbot_web's server too, for every robot of the fleet"/>
  <arg name="web_port" default="8080"/>

  <param name="mailbot/map_summary" command="rosrun mailbot_perception check_map '$(arg map)'"/>

  <include if="$(arg dispatcher)" file="$(find mailbot_service)/launch/dispatcher.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="db" value="$(arg db)"/>
    <arg name="robot_timeout" value="$(arg robot_timeout)"/>
    <arg name="drain_per_cost" value="$(arg drain_per_cost)"/>
  </include>
  <!-- Respawned: what it held is rebuilt as the robots ask again at their next post points (a robot
       between posts is unknown to a fresh manager until it reaches one). -->
  <node if="$(arg traffic)" pkg="mailbot_service" type="traffic_manager" name="traffic_manager" respawn="true" output="screen">
    <param name="map" value="$(arg map)"/>
  </node>
  <!-- the web server reads the fleet from the dispatcher's ~robots: operators see every robot -->
  <include if="$(arg web)" file="$(find mailbot_web)/launch/web.launch">
    <arg name="port" value="$(arg web_port)"/>
  </include>
</launch>
