cmake_minimum_required(VERSION 3.0.2)
project(mailbot_perception)
find_package(catkin REQUIRED COMPONENTS message_generation rospy std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs)
catkin_python_setup()
# The traffic manager's services (mailbot_service serves them): defined here, with their client,
# because mailbot_service already depends on this package for maps and A*.
add_service_files(FILES Reserve.srv Release.srv)
generate_messages(DEPENDENCIES std_msgs)
catkin_package(CATKIN_DEPENDS message_runtime rospy std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs)
catkin_install_python(PROGRAMS nodes/battery_translator nodes/hazard_translator nodes/sensor_node nodes/navigator nodes/map_markers nodes/check_map
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# maps/ is the repository's root folder, linked from here so that $(find mailbot_perception)/maps finds it
# in the source tree too; this package's loader defines and checks the format, so it owns the maps.
get_filename_component(maps_dir maps REALPATH)   # the folder itself, not the link
install(DIRECTORY ${maps_dir}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/maps)
# what check_asl --lint reads agent programs against (the launch files run it)
install(FILES percepts.manifest DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
