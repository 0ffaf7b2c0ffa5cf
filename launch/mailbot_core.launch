<!-- The part of the graph that is the same on the robot and on the simulator: the translators, the
     navigator, the reasoner and the rviz markers. Included by robot.launch and sim.launch. -->
<launch>
  <arg name="map"/>
  <arg name="asl"/>
  <arg name="agent_name" default="0"/>
  <arg name="publish_cycles" default="false"/>
  <!-- latched: each cycle perceives every sensor's newest message (a cycle under SAVI's own
       semantics, perception:=savi, sees only what arrived since the last one, and the paper's
       path following then often misses the line). -->
  <arg name="perception" default="latched"/>
  <!-- true: each action waits for the translator's answer (action_requests / action_status) and a
       failed one fails its goal; false: SAVI's, an action succeeds when published -->
  <arg name="action_feedback" default="false"/>
  <arg name="feedback_drive_time" default="0.15" doc="s one drive lasts with action_feedback"/>
  <arg name="traffic" default="" doc="the traffic manager the navigator asks for each edge (/traffic_manager), empty: none"/>
  <arg name="undock_backoff_time" default="2.5"
       doc="s the Create backs off its dock, facing it (create_driver's undock_turn 0); 0 where the driver turns it round itself"/>

  <!-- Checked while roslaunch reads this file, so a missing or broken map or program stops the
       launch with file:line: reason before any node starts (the same pattern as xacro). -->
  <param name="mailbot/map_summary" command="rosrun mailbot_perception check_map '$(arg map)'"/>
  <!-- lint: the program read against what the robot offers it (the translator's actions, the perception
       nodes' percepts, the user interface's messages); an error stops the launch, warnings are printed -->
  <param name="mailbot/asl_summary" command="rosrun jasonpy check_asl --lint '$(arg asl)'
      --manifest '$(find mailbot_actions)/actions.manifest' --manifest '$(find mailbot_perception)/percepts.manifest'
      --manifest '$(find mailbot_agent)/messages.manifest'"/>

  <node pkg="mailbot_perception" type="battery_translator" name="battery_translator" respawn="true"/>
  <node pkg="mailbot_perception" type="navigator" name="navigator" respawn="true">
    <param name="map" value="$(arg map)"/>
    <param name="traffic" value="$(arg traffic)"/>
    <!-- set once per launch: a respawned navigator goes on to the destination it had (it writes this) -->
    <param name="resume" value=""/>
  </node>
  <node pkg="mailbot_perception" type="map_markers" name="map_markers" respawn="true">
    <param name="map" value="$(arg map)"/>
  </node>
  <node pkg="mailbot_actions" type="action_translator" name="action_translator" respawn="true">
    <param name="action_feedback" value="$(arg action_feedback)"/>
    <!-- With feedback the agent corrects its course only when a drive is done (without, each cycle's
         drive replaces the last one at once): shorter drives keep the line in the sensor's view. -->
    <param if="$(arg action_feedback)" name="drive_time" value="$(arg feedback_drive_time)"/>
    <param name="undock_backoff_time" value="$(arg undock_backoff_time)"/>
  </node>
  <!-- The Create's bumpers, cliffs and wheel drops as percepts; the LEDs and songs for people. -->
  <node pkg="mailbot_perception" type="hazard_translator" name="hazard_translator" respawn="true"/>
  <node pkg="mailbot_actions" type="signals" name="signals" respawn="true"/>
  <arg name="respawn_reasoner" default="false"
       doc="true in a fleet: the dispatcher sees the new reasoner and sends it its request again"/>
  <!-- Alone, not respawned: a restarted agent would have lost its beliefs and its mission. Under the
       mail service it is: the dispatcher notices the new process and re-sends what it had. -->
  <node pkg="mailbot_agent" type="reasoner" name="reasoner" output="screen"
        required="$(eval not arg('respawn_reasoner'))" respawn="$(arg respawn_reasoner)">
    <param name="asl" value="$(arg asl)"/>
    <param name="agent_name" value="$(arg agent_name)"/>
    <param name="publish_cycles" value="$(arg publish_cycles)"/>
    <param name="perception_mode" value="$(arg perception)"/>
    <param name="action_feedback" value="$(arg action_feedback)"/>
    <!-- user: user_interface; dispatcher: the mail service (mailbot_service) -->
    <rosparam param="trusted_senders">[user, dispatcher]</rosparam>
  </node>
</launch>
