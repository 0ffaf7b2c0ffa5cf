<?xml version="1.0"?>
<package format="3">
  <name>mailbot_agent</name>
  <version>0.1.0</version>
  <description>SAVI ROS BDI for the mailbot: the reasoner node around the jasonpy interpreter, the
    mailUpdate progress protocol and the user interface.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <exec_depend>mailbot_common</exec_depend>  <!-- the node shell -->
  <depend>std_msgs</depend>
  <!-- msg/Action.msg and msg/ActionStatus.msg (action feedback) -->
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>jasonpy</exec_depend>
  <!-- the user interface checks post names against the map -->
  <exec_depend>mailbot_perception</exec_depend>
  <!-- what the launch files in this package's share start (launch/: robot.launch, sim.launch, rviz.launch) -->
  <exec_depend>mailbot_actions</exec_depend>
  <exec_depend>create_driver</exec_depend>
  <exec_depend>mailbot_sim</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbag</exec_depend>  <!-- the mind tool rebuilds a mind from a recorded bag -->
  <test_depend>python3-pytest</test_depend>
</package>
