<?xml version="1.0"?>
<package format="3">
  <name>jasonpy</name>
  <version>0.2.0</version>
  <description>A Jason-compatible AgentSpeak interpreter in pure Python (no ROS): the language, its
    reasoning cycle, Jason's standard library, the asl_debug and check_asl tools.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
</package>
