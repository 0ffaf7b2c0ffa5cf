<!-- The mail service on the web (rosrun mailbot_web server), respawned if it dies: it keeps nothing
     of its own but the users file. Include it beside dispatcher.launch, outside the robots' namespaces. -->
<launch>
  <arg name="host" default="127.0.0.1" doc="0.0.0.0 to serve the campus network"/>
  <arg name="port" default="8080"/>
  <arg name="robots" default="" doc="the fleet (default: the dispatcher's ~robots)"/>
  <arg name="users_db" default="" doc="the users file (default: users.db beside the dispatcher's store)"/>
  <arg name="rate_limit" default="10/60" doc="new requests per user: COUNT/SECONDS"/>
  <arg name="base_frames" default="{}" doc="robot -> base frame, where it is not ROBOT/base_footprint"/>

  <node pkg="mailbot_web" type="server" name="web" respawn="true" output="screen">
    <param name="host" value="$(arg host)"/>
    <param name="port" value="$(arg port)"/>
    <rosparam if="$(eval arg('robots') != '')" param="robots" subst_value="true">$(arg robots)</rosparam>
    <param if="$(eval arg('users_db') != '')" name="users_db" value="$(arg users_db)"/>
    <param name="rate_limit" value="$(arg rate_limit)"/>
    <rosparam param="base_frames" subst_value="true">$(arg base_frames)</rosparam>
  </node>
</launch>
