<?xml version="1.0"?>
<package format="3">
  <name>mailbot_actions</name>
  <version>0.1.0</version>
  <description>Action translator: agent actions to cmd_vel, dock, undock and setDestination.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <exec_depend>mailbot_common</exec_depend>  <!-- the node shell -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <!-- the wire format: actions and perceptions read with the agent's parser (jasonpy.wire) -->
  <exec_depend>jasonpy</exec_depend>
  <!-- action feedback: mailbot_agent/Action and ActionStatus, create_driver/ChargingState; the signals
       node: create_driver/DefineSong and PlaySong -->
  <exec_depend>mailbot_agent</exec_depend>
  <exec_depend>create_driver</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
