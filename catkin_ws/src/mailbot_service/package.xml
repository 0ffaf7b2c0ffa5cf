<?xml version="1.0"?>
<package format="3">
  <name>mailbot_service</name>
  <version>0.1.0</version>
  <description>The mail service: a durable request queue on SQLite, the dispatcher that hands
    requests to the robots of a fleet and follows their progress, and the `mail` CLI.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rosgraph</exec_depend>             <!-- the master: where each robot's reasoner answers -->
  <exec_depend>mailbot_common</exec_depend>      <!-- the node shell -->
  <exec_depend>jasonpy</exec_depend>             <!-- the messages to the robots (wire, Message) -->
  <exec_depend>mailbot_agent</exec_depend>       <!-- the outbox progress protocol -->
  <exec_depend>mailbot_perception</exec_depend>  <!-- the map and its A* for trip costs -->
  <test_depend>python3-pytest</test_depend>
  <!-- Its ROS tests run mailbot_sim's simulated robots; mailbot_sim depends on this package (the
       fleet), so declaring that here as a test_depend would make a cycle in catkin's build order. -->
</package>
