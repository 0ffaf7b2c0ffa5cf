<?xml version="1.0"?>
<package format="3">
  <name>mailbot_report</name>
  <version>0.1.0</version>
  <description>A mission's bag to the paper's evaluation figures 7-10, the path, the battery
    timeline and a key: value summary; also the live mission summary of the demo.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <!-- mission_log reads the agent's messages with the interpreter's literal reader -->
  <exec_depend>jasonpy</exec_depend>
  <!-- the map drawn under the path -->
  <exec_depend>mailbot_perception</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>  <!-- rosbags (PyPI, requirements.txt) reads the bags -->
  <test_depend>python3-pytest</test_depend>
</package>
