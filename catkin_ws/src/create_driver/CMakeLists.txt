cmake_minimum_required(VERSION 3.0.2)
project(create_driver)
find_package(catkin REQUIRED COMPONENTS message_generation rospy std_msgs geometry_msgs nav_msgs
  sensor_msgs diagnostic_msgs)
catkin_python_setup()
add_message_files(FILES ChargingState.msg Mode.msg Bumper.msg Cliff.msg DefineSong.msg PlaySong.msg)
generate_messages(DEPENDENCIES std_msgs)
catkin_package(CATKIN_DEPENDS message_runtime rospy std_msgs geometry_msgs nav_msgs sensor_msgs
  diagnostic_msgs)
catkin_install_python(PROGRAMS nodes/create_driver nodes/virtual_create
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
