cmake_minimum_required(VERSION 3.10)
project(yamabico_leg)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# ROS parts (the node, its messages, the driver plugins, leg_cmd, rostests). The core below links
# none of them.
set(YAMABICO_ROS_COMPONENTS
  roscpp rosgraph_msgs std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs visualization_msgs
  tf2 tf2_ros tf2_geometry_msgs urdf pluginlib)
find_package(catkin REQUIRED COMPONENTS ${YAMABICO_ROS_COMPONENTS} message_generation)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_message_files(FILES LegStatus.msg Reply.msg TerminatingCondition.msg MotionCommand.msg)
add_service_files(FILES Get.srv Update.srv SetInterval.srv ResetInterval.srv Execute.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES yamabico_leg_core
  CATKIN_DEPENDS message_runtime roscpp std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs
                 visualization_msgs tf2_ros pluginlib
)

# ---------------------------------------------------------------------------------------------
# Core: ROS-free (the standard library and Eigen only).
add_library(yamabico_leg_core
  src/core/leg_variables.cpp
  src/core/leg_parameters.cpp
  src/core/motion_command.cpp
  src/core/command_parser.cpp
  src/core/reply.cpp
  src/core/path_integration.cpp
  src/core/odometry.cpp
  src/core/kinematic_simulator.cpp
  src/core/transient_profiler.cpp
  src/core/event_locator.cpp
  src/core/leg_engine.cpp
)
target_include_directories(yamabico_leg_core PUBLIC include ${EIGEN3_INCLUDE_DIR})

# ---------------------------------------------------------------------------------------------
# The goal planner (ROS-free): goal pose -> command sequence, solved on the core.
add_library(yamabico_leg_planner
  src/planner/csc_path.cpp
  src/planner/plan_model.cpp
  src/planner/goal_planner.cpp
)
target_include_directories(yamabico_leg_planner PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(yamabico_leg_planner yamabico_leg_core)

# ---------------------------------------------------------------------------------------------
# Tools without ROS.
add_library(yamabico_leg_config src/tools/leg_config.cpp)
target_include_directories(yamabico_leg_config PUBLIC include)
target_link_libraries(yamabico_leg_config yamabico_leg_core yaml-cpp)

add_executable(leg_plan src/tools/leg_plan.cpp)
target_link_libraries(leg_plan yamabico_leg_config yamabico_leg_core CLI11::CLI11
                      nlohmann_json::nlohmann_json)
# Where leg_plan finds plot_leg_plan.py in a devel-space build (installed: beside the executable).
target_compile_definitions(leg_plan PRIVATE
  YAMABICO_LEG_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
install(TARGETS leg_plan RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/plot_leg_plan.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# ROS: leg_node, the wheel driver plugins, leg_cmd (include paths per target, never global, so
# that the core stays ROS-free).
set(YAMABICO_ROS_INCLUDES include src/ros ${catkin_INCLUDE_DIRS}
    ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})

add_library(yamabico_leg_ros
  src/ros/message_conversions.cpp
  src/ros/robot_geometry.cpp
  src/ros/leg_node.cpp
)
target_include_directories(yamabico_leg_ros PUBLIC ${YAMABICO_ROS_INCLUDES})
target_link_libraries(yamabico_leg_ros yamabico_leg_core ${catkin_LIBRARIES})
add_dependencies(yamabico_leg_ros ${PROJECT_NAME}_generate_messages_cpp)

add_executable(leg_node src/ros/leg_node_main.cpp)
target_link_libraries(leg_node yamabico_leg_ros)

add_library(yamabico_leg_drivers
  src/ros/drivers/kinematic_simulator_driver.cpp
  src/ros/drivers/joint_topic_driver.cpp
)
target_include_directories(yamabico_leg_drivers PUBLIC ${YAMABICO_ROS_INCLUDES})
target_link_libraries(yamabico_leg_drivers yamabico_leg_core ${catkin_LIBRARIES})

add_executable(leg_cmd src/tools/leg_cmd.cpp)
target_include_directories(leg_cmd PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(leg_cmd ${catkin_LIBRARIES})
add_dependencies(leg_cmd ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS leg_node leg_cmd yamabico_leg_ros yamabico_leg_drivers
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES wheel_driver_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch urdf config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/yamabico_leg/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(PROGRAMS scripts/demo_brain.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests.
if(CATKIN_ENABLE_TESTING)
  set(YAMABICO_CORE_TESTS
    test_leg_variables
    test_command_parser
    test_path_integration
    test_odometry
    test_kinematic_simulator
    test_transient_profiler
    test_leg_engine
    test_paper_examples
    test_leg_engine_properties
  )
  foreach(name ${YAMABICO_CORE_TESTS})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/core/${name}.cpp)
      catkin_add_gtest(${name} test/core/${name}.cpp)
      # catkin_add_gtest links gtest only: gtest_main (static) supplies main() unless the test has one.
      target_link_libraries(${name} yamabico_leg_core GTest::gtest_main)
    endif()
  endforeach()
  foreach(name test_pose2 test_csc_path test_plan_model test_goal_planner)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/planner/${name}.cpp)
      catkin_add_gtest(${name} test/planner/${name}.cpp)
      target_link_libraries(${name} yamabico_leg_planner yamabico_leg_core GTest::gtest_main)
    endif()
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_leg_plan.cpp)
    catkin_add_gtest(test_leg_plan test/tools/test_leg_plan.cpp)
    target_link_libraries(test_leg_plan yamabico_leg_config yamabico_leg_core)
    target_compile_definitions(test_leg_plan PRIVATE
      LEG_PLAN_EXECUTABLE="$<TARGET_FILE:leg_plan>"
      PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(test_leg_plan leg_plan)
    target_link_libraries(test_leg_plan nlohmann_json::nlohmann_json)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_leg_config.cpp)
    catkin_add_gtest(test_leg_config test/tools/test_leg_config.cpp)
    target_link_libraries(test_leg_config yamabico_leg_config yamabico_leg_core)
    target_compile_definitions(test_leg_config PRIVATE
      PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endif()

# ROS tests: a plain gtest of the URDF geometry and the conversions, and rostests that start
# leg_node with the simulator (test/ros/*.test).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_ros_units test/ros/test_ros_units.cpp)
  target_link_libraries(test_ros_units yamabico_leg_ros)
  target_compile_definitions(test_ros_units PRIVATE
    PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  foreach(name services sequences odometry namespaces urdf_geometry driver_fault burst prediction
          joint_topic_driver fast_clock)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/${name}.test)
      add_rostest_gtest(test_ros_${name} test/ros/${name}.test test/ros/test_${name}.cpp)
      target_include_directories(test_ros_${name} PRIVATE ${YAMABICO_ROS_INCLUDES} test/ros)
      target_link_libraries(test_ros_${name} yamabico_leg_ros)
      target_compile_definitions(test_ros_${name} PRIVATE
        LEG_CMD_EXECUTABLE="$<TARGET_FILE:leg_cmd>")
      add_dependencies(test_ros_${name} leg_node yamabico_leg_drivers leg_cmd)
    endif()
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/rviz_screenshot.test)
    add_rostest(test/ros/rviz_screenshot.test DEPENDENCIES leg_node yamabico_leg_drivers)
  endif()
endif()

# ---------------------------------------------------------------------------------------------
# Benchmarks (bench/README.md): plain programs on the core, built only on request
# (EXCLUDE_FROM_ALL, so a normal build does not pay for them) and run by bench/run, which writes
# bench/results.md. Google Benchmark (libbenchmark-dev) is optional: without it only
# bench_core_benchmark is missing.
find_package(benchmark QUIET)
set(YAMABICO_BENCH_PROGRAMS tick_callgrind termination_accuracy stop_rest_error odometry_error
    leg_plan_speed)
if(benchmark_FOUND)
  list(APPEND YAMABICO_BENCH_PROGRAMS core_benchmark)
endif()
foreach(name ${YAMABICO_BENCH_PROGRAMS})
  add_executable(bench_${name} EXCLUDE_FROM_ALL bench/${name}.cpp)
  target_link_libraries(bench_${name} yamabico_leg_core)
  set_target_properties(bench_${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
endforeach()
if(benchmark_FOUND)
  target_link_libraries(bench_core_benchmark benchmark::benchmark)
endif()
add_executable(bench_planner_accuracy EXCLUDE_FROM_ALL bench/planner_accuracy.cpp)
target_link_libraries(bench_planner_accuracy yamabico_leg_planner yamabico_leg_core)
set_target_properties(bench_planner_accuracy PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
# The brain of the leg_node benchmarks (bench/node_bench.py): a roscpp program, no core.
add_executable(bench_node_probe EXCLUDE_FROM_ALL bench/node_probe.cpp)
target_include_directories(bench_node_probe PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(bench_node_probe ${catkin_LIBRARIES})
add_dependencies(bench_node_probe ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(bench_node_probe PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
