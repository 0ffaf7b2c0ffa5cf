<?xml version="1.0"?>
<package format="3">
  <name>mailbot_sim</name>
  <version>0.1.0</version>
  <description>The robot's hardware, simulated: a virtual Create 2, line sensor and camera in a map's world.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <exec_depend>mailbot_common</exec_depend>  <!-- the node shell; the share lookup of maps, programs, launch files -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>std_srvs</exec_depend>  <!-- ~pause, ~unpause -->
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>mailbot_perception</exec_depend>
  <exec_depend>create_driver</exec_depend>
  <!-- the mission runner follows the agent's progress and summarises the run -->
  <exec_depend>mailbot_agent</exec_depend>
  <exec_depend>mailbot_report</exec_depend>
  <exec_depend>mailbot_actions</exec_depend>  <!-- the lockstep runner wires the action translator core -->
  <exec_depend>mailbot_service</exec_depend>  <!-- the fleet: the dispatcher core in lockstep, the demo's requests -->
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>jasonpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- cv2 with QR decoding and segno come from requirements.txt (PyPI), not Debian (P10) -->
</package>
