<?xml version="1.0"?>
<package format="3">
  <name>mailbot_web</name>
  <version>0.1.0</version>
  <description>The mail service on the web: staff request pick-ups and follow them, operators watch
    every request and robot on the tunnel map (FastAPI under uvicorn, live updates by SSE).</description>
  <maintainer email="team@mailbot.invalid">mailbot team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>mailbot_common</exec_depend>      <!-- the node shell -->
  <exec_depend>mailbot_service</exec_depend>     <!-- the dispatcher's services and request states -->
  <exec_depend>jasonpy</exec_depend>             <!-- the mind's text, outbox messages -->
  <exec_depend>mailbot_agent</exec_depend>       <!-- the mind topic, outbox progress lines -->
  <exec_depend>mailbot_perception</exec_depend>  <!-- the map -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>mailbot_sim</test_depend>
</package>
