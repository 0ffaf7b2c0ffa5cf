<!-- The whole fleet started from the server: fleet.launch here, and each robot's graph on its own
     computer through roslaunch's <machine> tags (roslaunch logs in over ssh and runs the nodes there).
     Each robot needs: the workspace built at the same path, an ssh key of the server's user in its
     authorized_keys and its host key in the server's known_hosts (roslaunch uses paramiko: no
     password prompt), and the env loader, a script that sources env.bash and runs its arguments
     (scripts/env-loader.sh), which also sets ROS_IP to the robot's own address. Edit the addresses;
     `roslaunch launch/fleet_machines.launch` then starts everything. -->
<launch>
  <arg name="map" default="$(find mailbot_perception)/maps/analogue.yaml"/>
  <arg name="user" default="pi"/>
  <arg name="env_loader" default="$(dirname)/../scripts/env-loader.sh"/>

  <include file="$(dirname)/fleet.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="robots" value="[mailbot1, mailbot2]"/>
  </include>

  <!-- default="true": the nodes after it run on that machine (roslaunch carries a default past the end
       of its group, so the server's nodes come first and each robot's machine just before its include) -->
  <group>
    <machine name="mailbot1" address="192.168.50.11" user="$(arg user)" env-loader="$(arg env_loader)" default="true"/>
    <include file="$(dirname)/robot.launch">
      <arg name="robot" value="mailbot1"/>
      <arg name="map" value="$(arg map)"/>
    </include>
  </group>
  <group>
    <machine name="mailbot2" address="192.168.50.12" user="$(arg user)" env-loader="$(arg env_loader)" default="true"/>
    <include file="$(dirname)/robot.launch">
      <arg name="robot" value="mailbot2"/>
      <arg name="map" value="$(arg map)"/>
    </include>
  </group>
</launch>
