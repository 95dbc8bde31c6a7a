# The ROS 1 adapter (docs/ros.md): rftaxis_ros (the taxis loop on a robot) and rftaxis_fake_robot
# (the simulator behind ROS topics), built against Debian's ROS packages (scripts/install-deps.sh).
#
# Debian's ROS headers do not compile as C++20 with g++ 12, so the nodes are C++17 and reach the
# library only through bridge/*.hpp, C++17-clean headers of a C++20 target (rftaxis_ros_bridge)
# that links the library privately (its C++20 usage requirement never reaches the nodes).
pkg_check_modules(RFTAXIS_ROS_PC QUIET IMPORTED_TARGET roscpp actionlib)
find_path(RFTAXIS_ROS_MSGS_DIR NAMES geometry_msgs/Twist.h nav_msgs/Odometry.h std_msgs/Header.h)
find_path(RFTAXIS_ROS_MOVE_BASE_DIR NAMES move_base_msgs/MoveBaseAction.h)
find_path(RFTAXIS_ROS_CLOCK_DIR NAMES rosgraph_msgs/Clock.h)
find_path(RFTAXIS_ROSBAG_DIR NAMES rosbag/bag.h rosbag/view.h)
find_library(RFTAXIS_ROSBAG_STORAGE_LIB NAMES rosbag_storage)
# rosbag/bag.h includes <pluginlib/class_loader.hpp>, which brings class_loader, rcpputils, rcutils and
# ament_index_cpp: Debian puts each one level down (include/pluginlib/pluginlib/...).
set(RFTAXIS_ROS_NESTED_INCLUDES "")
foreach(h pluginlib/class_loader.hpp class_loader/class_loader_core.hpp rcpputils/shared_library.hpp
          rcutils/shared_library.h ament_index_cpp/get_package_prefix.hpp)
  get_filename_component(n ${h} DIRECTORY)
  find_path(RFTAXIS_NESTED_${n} NAMES ${h} PATH_SUFFIXES ${n})
  if(NOT RFTAXIS_NESTED_${n})
    list(APPEND _missing_nested ${n})
  endif()
  list(APPEND RFTAXIS_ROS_NESTED_INCLUDES ${RFTAXIS_NESTED_${n}})
endforeach()
find_file(RFTAXIS_GENCPP NAMES gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_path(RFTAXIS_GENCPP_TEMPLATES NAMES msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_path(RFTAXIS_STD_MSGS_MSG NAMES Header.msg PATHS /usr/share/std_msgs/msg NO_DEFAULT_PATH)
# The ROS tools are Debian's Python 3 scripts: run the generator with the same interpreter.
find_program(RFTAXIS_ROS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_missing "")
foreach(v RFTAXIS_ROS_PC_FOUND RFTAXIS_ROS_MSGS_DIR RFTAXIS_ROS_MOVE_BASE_DIR RFTAXIS_ROS_CLOCK_DIR RFTAXIS_ROSBAG_DIR
          RFTAXIS_ROSBAG_STORAGE_LIB RFTAXIS_GENCPP RFTAXIS_GENCPP_TEMPLATES RFTAXIS_STD_MSGS_MSG RFTAXIS_ROS_PYTHON)
  if(NOT ${v})
    list(APPEND _missing ${v})
  endif()
endforeach()
if(_missing_nested)
  list(APPEND _missing "headers of ${_missing_nested}")
endif()
if(_missing)
  message(FATAL_ERROR "RFTAXIS_ROS is ON but ROS 1 parts are missing (${_missing}): run scripts/install-deps.sh, "
                      "or configure with -DRFTAXIS_ROS=OFF")
endif()

# wifi_sensor/Rssi and wifi_sensor/RssiMulti, generated from msg/ (the original package's
# definitions, so the MD5 sums match and a lab's sensor node talks to rftaxis_ros unchanged).
set(RFTAXIS_ROS_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_msg_headers "")
foreach(m Rssi RssiMulti)
  set(_h ${RFTAXIS_ROS_GEN}/wifi_sensor/${m}.h)
  add_custom_command(OUTPUT ${_h}
    COMMAND ${RFTAXIS_ROS_PYTHON} ${RFTAXIS_GENCPP} ${CMAKE_CURRENT_SOURCE_DIR}/msg/${m}.msg -p wifi_sensor
            -o ${RFTAXIS_ROS_GEN}/wifi_sensor -I wifi_sensor:${CMAKE_CURRENT_SOURCE_DIR}/msg
            -I std_msgs:${RFTAXIS_STD_MSGS_MSG} -e ${RFTAXIS_GENCPP_TEMPLATES}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/${m}.msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/Rssi.msg
    COMMENT "gencpp wifi_sensor/${m}" VERBATIM)
  list(APPEND _msg_headers ${_h})
endforeach()
add_custom_target(rftaxis_ros_msgs DEPENDS ${_msg_headers})
add_library(rftaxis_ros_messages INTERFACE)
target_include_directories(rftaxis_ros_messages SYSTEM INTERFACE ${RFTAXIS_ROS_GEN})
add_dependencies(rftaxis_ros_messages rftaxis_ros_msgs)

# The C++20 side: the facade over the library.
add_library(rftaxis_ros_bridge STATIC bridge/taxis_bridge.cpp bridge/fake_world.cpp)
target_include_directories(rftaxis_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bridge ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rftaxis_ros_bridge PUBLIC Eigen3::Eigen
                      PRIVATE rftaxis::experiment rftaxis::seek rftaxis::robot rftaxis::io yaml-cpp)
set_target_properties(rftaxis_ros_bridge PROPERTIES CXX_STANDARD 20 POSITION_INDEPENDENT_CODE ON)
rftaxis_warnings(rftaxis_ros_bridge)

# The C++17 side: everything that includes a ROS header.
add_library(rftaxis_ros_adapter STATIC node/velocity_control.cpp node/odometry_track.cpp node/rssi_input.cpp
                                       node/drives.cpp node/node_config.cpp node/node_params.cpp node/bag_replay.cpp)
target_include_directories(rftaxis_ros_adapter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_include_directories(rftaxis_ros_adapter SYSTEM PUBLIC ${RFTAXIS_ROS_MSGS_DIR} ${RFTAXIS_ROSBAG_DIR}
                           ${RFTAXIS_ROS_NESTED_INCLUDES})
target_link_libraries(rftaxis_ros_adapter PUBLIC rftaxis_ros_bridge rftaxis_ros_messages PkgConfig::RFTAXIS_ROS_PC
                      ${RFTAXIS_ROSBAG_STORAGE_LIB})
set_target_properties(rftaxis_ros_adapter PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
rftaxis_warnings(rftaxis_ros_adapter)

# A catkin-style tree that roslaunch resolves (pkg="rftaxis_ros"): lib/rftaxis_ros/<node>,
# share/rftaxis_ros/{package.xml, launch/, scenarios/}, share/rftaxis_ros/lib -> ../../lib/rftaxis_ros.
# In the build: ${RFTAXIS_ROS_DEVEL}; installed: the same under the prefix.
set(RFTAXIS_ROS_DEVEL ${CMAKE_BINARY_DIR}/ros_devel CACHE INTERNAL "")
set(_share ${RFTAXIS_ROS_DEVEL}/share/rftaxis_ros)
configure_file(package.xml.in ${_share}/package.xml @ONLY)
file(MAKE_DIRECTORY ${RFTAXIS_ROS_DEVEL}/lib/rftaxis_ros)
file(TOUCH ${RFTAXIS_ROS_DEVEL}/.catkin)
file(CREATE_LINK ../../lib/rftaxis_ros ${_share}/lib SYMBOLIC)
file(GLOB _launch CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/launch/*.launch)
file(GLOB _scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/ros/*.yaml)
foreach(f IN LISTS _launch)
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${_share}/launch/${_name} COPYONLY)
endforeach()
foreach(f IN LISTS _scenarios)
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${_share}/scenarios/${_name} COPYONLY)
endforeach()

foreach(node rftaxis_ros rftaxis_fake_robot)
  if(node STREQUAL rftaxis_ros)
    add_executable(${node} node/rftaxis_ros.cpp)
  else()
    add_executable(${node} node/fake_robot.cpp)
  endif()
  target_link_libraries(${node} PRIVATE rftaxis_ros_adapter)
  set_target_properties(${node} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                        RUNTIME_OUTPUT_DIRECTORY ${RFTAXIS_ROS_DEVEL}/lib/rftaxis_ros)
  rftaxis_warnings(${node})
endforeach()
add_custom_target(rftaxis_ros_nodes DEPENDS rftaxis_ros rftaxis_fake_robot)

install(TARGETS rftaxis_ros rftaxis_fake_robot RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/rftaxis_ros)
install(FILES ${_share}/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis_ros)
install(FILES ${_launch} DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis_ros/launch)
install(FILES ${_scenarios} DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis_ros/scenarios)
install(FILES msg/Rssi.msg msg/RssiMulti.msg DESTINATION ${CMAKE_INSTALL_DATADIR}/rftaxis_ros/msg)
install(CODE "file(CREATE_LINK ../../${CMAKE_INSTALL_LIBDIR}/rftaxis_ros
                   \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/rftaxis_ros/lib SYMBOLIC)")

if(RFTAXIS_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/ros ${CMAKE_BINARY_DIR}/tests/ros)
endif()
