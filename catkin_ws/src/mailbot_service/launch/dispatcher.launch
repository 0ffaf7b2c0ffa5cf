<!-- The mail service's dispatcher, respawned if it dies: it reloads its store and asks each robot
     what it is doing, so a restart loses no request. The robots' graphs run in namespaces named
     after them (sim.launch / robot.launch with agent_name:=ROBOT inside <group ns="ROBOT">). -->
<launch>
  <arg name="map" default="$(find mailbot_perception)/maps/analogue.yaml"/>
  <arg name="robots" default="[mailbot1]" doc="the fleet, a YAML list of robot (namespace and agent) names"/>
  <arg name="db" default="" doc="the request store (default: $ROS_HOME/mailbot_service/requests.db)"/>
  <arg name="robot_timeout" default="60.0"/>
  <arg name="drain_per_cost" default="0.02" doc="charge ratio a robot uses per unit of A* cost (the battery check)"/>
  <!-- the choice of robot (mailbot_service.dispatch.Config; the node's ~params of the same names) -->
  <arg name="in_the_way" default="4.0" doc="A* cost added per other robot standing on a robot's way to the sender"/>
  <arg name="wait_for_busy" default="true" doc="a request waits for a busy robot that gets to its sender sooner"/>
  <arg name="stop_cost" default="2.0" doc="cost of a stop at a post, for a busy robot's time left"/>
  <arg name="lookahead" default="4" doc="queued requests looked at when the oldest waits for a busy robot"/>
  <arg name="max_skips" default="2" doc="times an older request may be passed over for one nearer the one idle robot"/>

  <node pkg="mailbot_service" type="dispatcher" name="dispatcher" respawn="true" output="screen">
    <param name="map" value="$(arg map)"/>
    <rosparam param="robots" subst_value="true">$(arg robots)</rosparam>
    <param if="$(eval arg('db') != '')" name="db" value="$(arg db)"/>
    <param name="robot_timeout" value="$(arg robot_timeout)"/>
    <param name="drain_per_cost" value="$(arg drain_per_cost)"/>
    <param name="in_the_way" value="$(arg in_the_way)"/>
    <param name="wait_for_busy" value="$(arg wait_for_busy)"/>
    <param name="stop_cost" value="$(arg stop_cost)"/>
    <param name="lookahead" value="$(arg lookahead)"/>
    <param name="max_skips" value="$(arg max_skips)"/>
  </node>
</launch>
