cmake_minimum_required(VERSION 3.0.2)
project(mailbot_agent)
find_package(catkin REQUIRED COMPONENTS message_generation rospy std_msgs)
catkin_python_setup()
# action feedback (~action_feedback): requests on action_requests, answers on action_status
add_message_files(FILES Action.msg ActionStatus.msg)
generate_messages(DEPENDENCIES std_msgs)
catkin_package(CATKIN_DEPENDS message_runtime rospy std_msgs)
catkin_install_python(PROGRAMS nodes/reasoner nodes/user_interface DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# launch/ and asl/ are the repository's root folders, linked from here so that $(find mailbot_agent) finds
# them in the source tree too: the launch files bring up the agent's graph around its required reasoner,
# and asl/ holds the programs that reasoner runs.
foreach(folder launch asl)
  get_filename_component(real ${folder} REALPATH)   # the folder itself, not the link
  install(DIRECTORY ${real}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/${folder})
endforeach()
# what check_asl --lint reads agent programs against (the launch files run it)
install(FILES messages.manifest DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS nodes/mind DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})   # the mind inspector
