<?xml version="1.0"?>
<package format="3">
  <name>mailbot_common</name>
  <version>0.1.0</version>
  <description>What every mailbot package shares and none owns: the node shell (stop on SIGINT and
    SIGTERM within seconds, a bad configuration refused with one line), polling, the retry backoff and where a package's data is.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <!-- node_main only; stop_signals and backoff are plain Python -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>  <!-- share: a package's data, as $(find pkg) -->
  <test_depend>python3-pytest</test_depend>
</package>
