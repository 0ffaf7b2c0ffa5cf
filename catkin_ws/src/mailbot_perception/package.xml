<?xml version="1.0"?>
<package format="3">
  <name>mailbot_perception</name>
  <version>0.1.0</version>
  <description>Battery translator, line-sensor and QR-camera node, A* navigator and rviz map markers.</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>  <!-- srv/: the traffic manager's Reserve, Release -->
  <exec_depend>message_runtime</exec_depend>
  <depend>rospy</depend>
  <exec_depend>mailbot_common</exec_depend>  <!-- the node shell; the share lookup of maps, programs, launch files -->
  <depend>std_msgs</depend>
  <exec_depend>create_driver</exec_depend>  <!-- Bumper, Cliff: the hazard translator -->
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <!-- the wire format: perceptions written and read with the agent's parser (jasonpy.wire) -->
  <exec_depend>jasonpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- QR decoding needs an OpenCV with QUIRC: the venv's opencv-python-headless (requirements.txt);
       Debian's python3-opencv imports but cannot decode. The default decoder is the PyPI `zxing-cpp`
       (requirements.txt, no rosdep key), as A* is the PyPI `astar` package. -->
  <exec_depend>python3-opencv</exec_depend>
  <!-- the map schema is pydantic 2 from requirements.txt (PyPI): Debian 12's python3-pydantic is 1.10.
       Post names are checked with jasonpy's reader (the jasonpy exec_depend of the wire format). -->
  <!-- only on the robot, for the line sensor's gpio backend -->
  <exec_depend>python3-rpi.gpio</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
