<?xml version="1.0"?>
<package format="3">
  <name>create_driver</name>
  <version>0.1.0</version>
  <description>iRobot Create 2 Open Interface driver over pyserial, with create_autonomy's topics,
    and a virtual Create 2 on a pseudo-terminal for tests and the simulator.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>rospy</depend>
  <exec_depend>mailbot_common</exec_depend>  <!-- the node shell -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>rosgraph</exec_depend>  <!-- the virtual Create node's master lookup -->
  <exec_depend>python3-serial</exec_depend>
  <test_depend>python3-hypothesis</test_depend>
</package>
