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
  tf2 tf2_ros tf2_geometry_msgs urdf pluginlib diagnostic_msgs diagnostic_updater
  dynamic_reconfigure actionlib actionlib_msgs)
find_package(catkin REQUIRED COMPONENTS ${YAMABICO_ROS_COMPONENTS} message_generation)
# Eigen: the kinematic simulator's 2-D displacements and rotations (in .cpp files only).
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_message_files(FILES LegStatus.msg Reply.msg TerminatingCondition.msg MotionCommand.msg)
add_service_files(FILES Get.srv Update.srv SetInterval.srv ResetInterval.srv Execute.srv
                  GetReplies.srv CancelCommands.srv)
# leg/sequence (doc/contract.md 7.4).
add_action_files(FILES ExecuteSequence.action)
generate_messages(DEPENDENCIES std_msgs actionlib_msgs)
# leg_node's runtime settings (doc/contract.md 7.3): yamabico_leg/LegConfig.h. Before
# catkin_package(), as the macro requires.
generate_dynamic_reconfigure_options(cfg/Leg.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES yamabico_leg_core yamabico_leg_boards
  CATKIN_DEPENDS message_runtime roscpp std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs
                 visualization_msgs tf2_ros pluginlib diagnostic_msgs diagnostic_updater
                 dynamic_reconfigure actionlib actionlib_msgs
)

# ---------------------------------------------------------------------------------------------
# Core: ROS-free (the standard library and Eigen only).
add_library(yamabico_leg_core
  src/core/leg_variables.cpp
  src/core/leg_parameters.cpp
  src/core/motion_command.cpp
  src/core/parser/command_lexer.cpp
  src/core/parser/token_cursor.cpp
  src/core/parser/value_parser.cpp
  src/core/command_parser.cpp
  src/core/reply.cpp
  src/core/path_integration.cpp
  src/core/odometry.cpp
  src/core/odometry_covariance.cpp
  src/core/gyro_heading.cpp
  src/core/kinematic_simulator.cpp
  src/core/transient_profiler.cpp
  src/core/event_locator.cpp
  src/core/run_to_rest.cpp
  src/core/number_text.cpp
  src/core/engine/condition_model.cpp
  src/core/engine/coordinate_base.cpp
  src/core/engine/control_commands.cpp
  src/core/engine/engine_units.cpp
  src/core/engine/interval_signals.cpp
  src/core/engine/motion.cpp
  src/core/engine/odometry_step.cpp
  src/core/engine/period_planner.cpp
  src/core/engine/reply_log.cpp
  src/core/engine/safety.cpp
  src/core/leg_engine.cpp
  # The one parameter schema (ROS-free), shared by leg_plan and leg_node.
  src/params/parameter_rows.cpp
  src/params/parameter_schema.cpp
  src/params/parameter_values.cpp
  src/params/core_parameters.cpp
)
target_include_directories(yamabico_leg_core PUBLIC include ${EIGEN3_INCLUDE_DIR})
# The schema as JSON, read by scripts/gen_parameters.py (a developer tool: not installed).
# Built into the build space, not the devel space: only developers run it, so it is not installed
# (the install-space test checks that every program of the devel space is).
add_executable(parameter_schema_json src/params/parameter_schema_json.cpp)
target_link_libraries(parameter_schema_json yamabico_leg_core)
set_target_properties(parameter_schema_json PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tools)

# ---------------------------------------------------------------------------------------------
# Motor boards on a serial line (ROS-free, the standard library only): the serial port and the
# RoboClaw and ODrive codecs (doc/real_bases.md), under the wheel driver plugins.
add_library(yamabico_leg_boards
  src/boards/board_session.cpp
  src/boards/odrive_codec.cpp
  src/boards/odrive_protocol.cpp
  src/boards/roboclaw_codec.cpp
  src/boards/roboclaw_protocol.cpp
  src/boards/serial_port.cpp
)
target_include_directories(yamabico_leg_boards PUBLIC include)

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
add_library(yamabico_leg_config src/tools/leg_config.cpp src/tools/text_file.cpp)
target_include_directories(yamabico_leg_config PUBLIC include)
target_link_libraries(yamabico_leg_config yamabico_leg_core yaml-cpp)

add_executable(leg_plan src/tools/leg_plan.cpp)
target_link_libraries(leg_plan yamabico_leg_config yamabico_leg_core CLI11::CLI11
                      nlohmann_json::nlohmann_json)
# Where leg_plan finds plot_leg_plan.py in a devel-space build (installed: beside the executable).
target_compile_definitions(leg_plan PRIVATE
  YAMABICO_LEG_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
install(PROGRAMS scripts/plot_leg_plan.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# leg_teleop's keys, speed steps and hold detection (ROS-free; static: nothing to install).
add_library(yamabico_leg_teleop STATIC src/tools/teleop_keymap.cpp)
target_include_directories(yamabico_leg_teleop PUBLIC src/tools)
# leg_calibrate's UMBmark maths (ROS-free; static: nothing to install).
add_library(yamabico_leg_umbmark STATIC src/tools/umbmark.cpp)
target_include_directories(yamabico_leg_umbmark PUBLIC src/tools)

# ---------------------------------------------------------------------------------------------
# ROS: leg_node, the wheel driver plugins, leg_cmd (include paths per target, never global, so
# that the core stays ROS-free). The generated headers (devel space's include/) need no entry:
# generate_messages() and generate_dynamic_reconfigure_options() add that directory themselves.
set(YAMABICO_ROS_INCLUDES include src/ros ${catkin_INCLUDE_DIRS})
# ROS's include directories as an imported target: yamabico_leg_ros links it PUBLIC, so what links
# yamabico_leg_ros gets them too (an external path in target_include_directories(PUBLIC) would
# be exported as a fixed string). Not SYSTEM: the same -I flags as a plain include path.
add_library(yamabico_leg_catkin_includes INTERFACE IMPORTED)
set_target_properties(yamabico_leg_catkin_includes PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${catkin_INCLUDE_DIRS}" SYSTEM FALSE)

add_library(yamabico_leg_ros
  src/ros/message_conversions.cpp
  src/ros/robot_geometry.cpp
  src/ros/node_options.cpp
  src/ros/loop_clock.cpp
  src/ros/request_queue.cpp
  src/ros/driver_tap.cpp
  src/ros/control_loop.cpp
  src/ros/control_loop_on_loop.cpp
  src/ros/imu_input.cpp
  src/ros/leg_interface.cpp
  src/ros/path_visualizer.cpp
  src/ros/leg_publishers.cpp
  src/ros/tick_publishers.cpp
  src/ros/world_frame.cpp
  src/ros/reply_history.cpp
  src/ros/leg_diagnostics.cpp
  src/ros/leg_reconfigure.cpp
  src/ros/leg_node.cpp
  src/ros/master_watch.cpp
  src/ros/ros_parameters.cpp
  src/ros/size_checks.cpp
  src/ros/heap_trim.cpp
  src/ros/sequence_action_server.cpp
  src/ros/shutdown_requests.cpp
  src/ros/run_id.cpp
)
target_include_directories(yamabico_leg_ros PUBLIC include src/ros)
target_link_libraries(yamabico_leg_ros yamabico_leg_catkin_includes yamabico_leg_core
                      ${catkin_LIBRARIES})
add_dependencies(yamabico_leg_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

add_executable(leg_node src/ros/leg_node_main.cpp)
target_link_libraries(leg_node yamabico_leg_ros)

add_library(yamabico_leg_drivers
  src/ros/drivers/kinematic_simulator_driver.cpp
  src/ros/drivers/joint_topic_driver.cpp
  src/ros/drivers/serial_board_driver.cpp
  src/ros/drivers/roboclaw_driver.cpp
  src/ros/drivers/odrive_driver.cpp
)
target_include_directories(yamabico_leg_drivers PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(yamabico_leg_drivers yamabico_leg_ros yamabico_leg_core yamabico_leg_boards
                      ${catkin_LIBRARIES})

add_executable(leg_cmd src/tools/leg_cmd.cpp)
target_include_directories(leg_cmd PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(leg_cmd yamabico_leg_ros ${catkin_LIBRARIES})
add_dependencies(leg_cmd ${PROJECT_NAME}_generate_messages_cpp)

add_executable(leg_calibrate src/tools/leg_calibrate.cpp)
target_include_directories(leg_calibrate PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(leg_calibrate yamabico_leg_umbmark ${catkin_LIBRARIES})
add_dependencies(leg_calibrate ${PROJECT_NAME}_generate_messages_cpp)
add_executable(leg_teleop src/tools/leg_teleop.cpp)
target_include_directories(leg_teleop PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(leg_teleop yamabico_leg_teleop ${catkin_LIBRARIES})

# Every shared library (the core, yamabico_leg_config and yamabico_leg_planner too: leg_node,
# leg_plan and leg_planner load them) and every executable. test/install/test_install_space.sh
# checks that the install space runs on its own.
install(TARGETS yamabico_leg_core yamabico_leg_boards yamabico_leg_config yamabico_leg_planner
                yamabico_leg_ros yamabico_leg_drivers leg_node leg_cmd leg_calibrate leg_plan leg_teleop
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES wheel_driver_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch urdf config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/yamabico_leg/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(PROGRAMS scripts/demo_brain.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The RoboClaw and ODrive emulators on a pseudo-terminal (doc/real_bases.md "Board emulators").
install(PROGRAMS scripts/board_emulator DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The other executable files are developer tools run from the source tree, never by rosrun
# (scripts/build, test, sanitize, install-deps, demo, ros_demo, panel_screenshot.py, write_junit.py,
# gen_parameters.py, code_sizes.py; bench/run, callgrind_ticks.sh, node_bench.py, soak.py;
# fuzz/run). catkin_lint cannot scope an ignore to files; test/install/test_install_space.sh instead checks that every program of the
# devel space is installed and starts from the install space.
#catkin_lint: ignore uninstalled_script

# ---------------------------------------------------------------------------------------------
# The rviz panel yamabico_leg/LegPanel (doc/contract.md 7.6, doc/ros_api.md "The rviz panel") and
# the reply sequencing it shares with leg_cmd (doc/contract.md 7.7).
target_sources(yamabico_leg_ros PRIVATE src/ros/reply_sequencer.cpp src/ros/reply_text.cpp
                                       src/ros/run_watch.cpp)
find_package(rviz REQUIRED)
find_package(Qt5 REQUIRED COMPONENTS Widgets)
add_library(yamabico_leg_rviz src/rviz/leg_panel.cpp src/rviz/panel_text.cpp src/rviz/call_lanes.cpp)
set_target_properties(yamabico_leg_rviz PROPERTIES AUTOMOC ON)
target_include_directories(yamabico_leg_rviz PRIVATE ${YAMABICO_ROS_INCLUDES} src/rviz)
# rviz's headers (and OGRE's) are not ours: no warnings from them.
target_include_directories(yamabico_leg_rviz SYSTEM PRIVATE ${rviz_INCLUDE_DIRS})
target_link_libraries(yamabico_leg_rviz yamabico_leg_ros ${rviz_LIBRARIES} Qt5::Widgets
                      ${catkin_LIBRARIES})
add_dependencies(yamabico_leg_rviz ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS yamabico_leg_rviz
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES rviz_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------------
# The leg engine's invariants checked from the outside (test/core/leg_engine_invariants.h), shared
# by test_leg_engine_properties and fuzz_leg_engine; built only for them.
add_library(yamabico_leg_engine_invariants STATIC EXCLUDE_FROM_ALL
  test/core/leg_engine_invariants.cpp test/core/leg_engine_reply_invariants.cpp)
target_link_libraries(yamabico_leg_engine_invariants yamabico_leg_core)
# The property tests' random scenarios (test/core/leg_engine_scenarios.h) run under them.
add_library(yamabico_leg_engine_scenarios STATIC EXCLUDE_FROM_ALL
  test/core/leg_engine_scenario_generator.cpp test/core/leg_engine_scenario_runner.cpp)
target_link_libraries(yamabico_leg_engine_scenarios yamabico_leg_engine_invariants)

# ---------------------------------------------------------------------------------------------
# libFuzzer targets (fuzz/fuzz_*.cpp), clang only and built only on request (EXCLUDE_FROM_ALL):
# scripts/sanitize builds them in its own clang + ASan + UBSan build, where the core is compiled
# with -fsanitize=fuzzer-no-link (coverage), and fuzz/run runs them.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  file(GLOB YAMABICO_FUZZERS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
       ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(file ${YAMABICO_FUZZERS})
    get_filename_component(name ${file} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL fuzz/${file})
    target_link_libraries(${name} yamabico_leg_core yamabico_leg_boards)
    if(name STREQUAL "fuzz_leg_engine")
      target_link_libraries(${name} yamabico_leg_engine_invariants)
    endif()
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# Benchmarks (bench/README.md): plain programs on the core, built only on request
# (EXCLUDE_FROM_ALL, so a normal build does not pay for them) and run by bench/run, which writes
# bench/results.md. Google Benchmark (libbenchmark-dev) is optional: without it only
# bench_core_benchmark is missing.
# The bench_* programs (here and the two roscpp ones further down) and parameter_schema_json are
# developer tools and not installed; catkin_lint cannot scope an ignore to targets: the install-space test checks that
# every program of the devel space is installed.
#catkin_lint: ignore uninstalled_target
find_package(benchmark QUIET)
set(YAMABICO_BENCH_PROGRAMS tick_callgrind termination_accuracy stop_rest_error odometry_error
    leg_plan_speed odometry_trust)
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

# ---------------------------------------------------------------------------------------------
# leg_planner (doc/contract.md 7.5, doc/planner.md "leg_planner (node)"): goal poses
# (move_base_simple/goal, the move_base action) planned by yamabico_leg_planner and run through
# leg/sequence.
find_package(move_base_msgs REQUIRED)
add_executable(leg_planner src/ros/planner/leg_planner_main.cpp src/ros/planner/leg_planner.cpp
  src/ros/planner/planner_options.cpp)
target_include_directories(leg_planner PRIVATE ${YAMABICO_ROS_INCLUDES}
                           ${move_base_msgs_INCLUDE_DIRS})
target_link_libraries(leg_planner yamabico_leg_planner yamabico_leg_ros ${catkin_LIBRARIES})
add_dependencies(leg_planner ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS leg_planner RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Nodelet (doc/multi_robot.md, "Nodelet"): yamabico_leg/LegNodelet, the same LegNode as leg_node
# in a nodelet manager (nodelet_plugins.xml, exported in package.xml); the bare roscpp node the
# node benchmarks compare leg_node with (bench/bare_node.cpp).
find_package(nodelet REQUIRED)
add_library(yamabico_leg_nodelet src/ros/leg_nodelet.cpp)
target_include_directories(yamabico_leg_nodelet PRIVATE ${YAMABICO_ROS_INCLUDES}
                           ${nodelet_INCLUDE_DIRS})
target_link_libraries(yamabico_leg_nodelet yamabico_leg_ros ${nodelet_LIBRARIES}
                      ${catkin_LIBRARIES})
install(TARGETS yamabico_leg_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
add_executable(bench_bare_node EXCLUDE_FROM_ALL bench/bare_node.cpp)
target_include_directories(bench_bare_node PRIVATE ${YAMABICO_ROS_INCLUDES})
target_link_libraries(bench_bare_node ${catkin_LIBRARIES})
add_dependencies(bench_bare_node ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(bench_bare_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

# ---------------------------------------------------------------------------------------------
# Tests, by kind (test/README.md says which is which and how to run one). A listed test whose file
# is missing is a configure error, never a silent skip.
function(yamabico_require_test_files)
  foreach(file ${ARGN})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
      message(FATAL_ERROR "yamabico_leg: the listed test file ${file} does not exist")
    endif()
  endforeach()
endfunction()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)

  # --- Plain gtests without ROS: the core (test/core), its engine units (test/core/engine), the
  # parameter schema (test/params), the goal planner (test/planner), the tools (test/tools) and the
  # panel's Qt-free parts (test/rviz).
  set(YAMABICO_CORE_TESTS
    test_leg_variables
    test_command_parser
    test_command_parser_errors
    test_motion_command
    test_path_integration
    test_wheel_profile
    test_odometry
    test_odometry_covariance
    test_gyro_heading
    test_geometry_corrections
    test_kinematic_simulator
    test_kinematic_simulator_options
    test_transient_profiler
    test_leg_engine
    test_leg_engine_and_stop
    test_leg_engine_queue
    test_leg_engine_variables
    test_paper_examples
    test_leg_engine_properties
    test_leg_engine_regressions
    test_hostile_inputs
    test_velocity_and_stop
    test_reconfigure
    test_cancel_commands
    test_number_text
    test_run_to_rest
    test_year_offsets
  )
  foreach(name ${YAMABICO_CORE_TESTS})
    yamabico_require_test_files(test/core/${name}.cpp)
    catkin_add_gtest(${name} test/core/${name}.cpp)
    # catkin_add_gtest links gtest only: gtest_main (static) supplies main() unless the test has one.
    target_link_libraries(${name} yamabico_leg_core GTest::gtest_main)
  endforeach()
  foreach(name test_leg_engine_properties test_leg_engine_regressions)
    target_link_libraries(${name} yamabico_leg_engine_scenarios)
  endforeach()
  # The paper's sequences, run at a year's offsets.
  target_compile_definitions(test_year_offsets PRIVATE
    PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  set(YAMABICO_ENGINE_TESTS
    test_condition_model
    test_control_commands
    test_coordinate_base
    test_interval_signals
    test_motion
    test_period_planner
    test_reply_log
    test_safety
    test_world_correction
  )
  foreach(name ${YAMABICO_ENGINE_TESTS})
    yamabico_require_test_files(test/core/engine/${name}.cpp)
    catkin_add_gtest(${name} test/core/engine/${name}.cpp)
    target_link_libraries(${name} yamabico_leg_core GTest::gtest_main)
  endforeach()
  yamabico_require_test_files(test/params/test_parameter_schema.cpp
                              test/params/test_parameter_values.cpp)
  foreach(name test_parameter_schema test_parameter_values)
    catkin_add_gtest(${name} test/params/${name}.cpp)
    target_link_libraries(${name} yamabico_leg_core GTest::gtest_main)
  endforeach()
  foreach(name test_pose2 test_csc_path test_plan_model test_goal_planner)
    yamabico_require_test_files(test/planner/${name}.cpp)
    catkin_add_gtest(${name} test/planner/${name}.cpp)
    target_link_libraries(${name} yamabico_leg_planner yamabico_leg_core GTest::gtest_main)
  endforeach()
  yamabico_require_test_files(test/tools/test_leg_plan.cpp test/tools/test_leg_config.cpp)
  catkin_add_gtest(test_leg_plan test/tools/test_leg_plan.cpp)
  target_link_libraries(test_leg_plan yamabico_leg_config yamabico_leg_core)
  target_compile_definitions(test_leg_plan PRIVATE
    LEG_PLAN_EXECUTABLE="$<TARGET_FILE:leg_plan>"
    PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(test_leg_plan leg_plan)
  target_link_libraries(test_leg_plan nlohmann_json::nlohmann_json)
  catkin_add_gtest(test_leg_config test/tools/test_leg_config.cpp)
  target_link_libraries(test_leg_config yamabico_leg_config yamabico_leg_core)
  target_compile_definitions(test_leg_config PRIVATE
    PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # config/default.yaml and doc/parameters.md's table against the schema; the text file
  # reader of leg_plan.
  yamabico_require_test_files(test/tools/test_parameter_files.cpp test/tools/test_text_file.cpp)
  foreach(name test_parameter_files test_text_file)
    catkin_add_gtest(${name} test/tools/${name}.cpp)
    target_link_libraries(${name} yamabico_leg_config yamabico_leg_core GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
  yamabico_require_test_files(test/tools/test_teleop_keymap.cpp)
  catkin_add_gtest(test_teleop_keymap test/tools/test_teleop_keymap.cpp)
  target_link_libraries(test_teleop_keymap yamabico_leg_teleop GTest::gtest_main)
  yamabico_require_test_files(test/tools/test_umbmark.cpp)
  catkin_add_gtest(test_umbmark test/tools/test_umbmark.cpp)
  target_link_libraries(test_umbmark yamabico_leg_umbmark GTest::gtest_main)
  # The serial port, the board codecs and protocols (test/boards).
  foreach(name test_serial_port test_roboclaw_codec test_odrive_codec test_roboclaw_protocol
           test_odrive_protocol test_board_session)
    yamabico_require_test_files(test/boards/${name}.cpp test/boards/board_period.h)
    catkin_add_gtest(${name} test/boards/${name}.cpp)
    target_link_libraries(${name} yamabico_leg_boards GTest::gtest_main)
  endforeach()
  # The codecs against scripts/board_emulator (two implementations written apart), and the
  # drivers' core on it (BoardSession above the protocols), also on leg_node's threads (built
  # with TSan by scripts/tsan too); board_emulator_process.h runs it.
  foreach(name test_board_emulator_codec test_board_session_emulator test_board_session_threads)
    yamabico_require_test_files(test/boards/${name}.cpp test/boards/board_emulator_process.h)
    catkin_add_gtest(${name} test/boards/${name}.cpp)
    target_link_libraries(${name} yamabico_leg_boards GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
  target_include_directories(test_board_session_threads PRIVATE src/ros)
  # scripts/board_emulator over its pseudo-terminal: bytes from the manuals and an independent CRC.
  yamabico_require_test_files(test/tools/test_board_emulator.py scripts/board_emulator)
  catkin_run_tests_target(tools board_emulator board_emulator.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_board_emulator.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/board_emulator.xml ${CMAKE_CURRENT_SOURCE_DIR}/scripts/board_emulator")
  # The panel's error marks (no ROS, no Qt) and its call lanes.
  yamabico_require_test_files(test/rviz/test_panel_text.cpp test/rviz/test_call_lanes.cpp)
  catkin_add_gtest(test_panel_text test/rviz/test_panel_text.cpp src/rviz/panel_text.cpp)
  target_include_directories(test_panel_text PRIVATE src/rviz)
  target_link_libraries(test_panel_text yamabico_leg_core GTest::gtest_main)
  catkin_add_gtest(test_call_lanes test/rviz/test_call_lanes.cpp src/rviz/call_lanes.cpp)
  target_include_directories(test_call_lanes PRIVATE src/rviz src/ros)
  target_link_libraries(test_call_lanes GTest::gtest_main)
  # The thread-handoff units from several threads (also built with TSan by scripts/tsan).
  catkin_add_gtest(test_handoff_threads test/ros/unit/test_handoff_threads.cpp
    src/ros/request_queue.cpp src/rviz/call_lanes.cpp)
  target_include_directories(test_handoff_threads PRIVATE src/rviz src/ros)
  target_link_libraries(test_handoff_threads GTest::gtest_main)

  # --- Plain gtests of ROS-side units, no master (test/ros/unit).
  # The URDF geometry and the conversions; the rosparam loader against leg_plan's YAML loader
  # (same values, same messages); the node's units; the diagnostics; cfg/Leg.cfg against the
  # parameter schema and the runtime settings' checks; DriverTap's checks of any plugin's readings
  # against a fake WheelDriver; ReplyHistory, the ring behind leg/replies, bounded in messages and
  # bytes, and from the control and spinner threads at once (also built with TSan by
  # scripts/tsan); the sequence outcome; ReplySequencer and the reply lines.
  set(YAMABICO_ROS_UNIT_TESTS test_ros_units test_ros_parameters test_node_units
      test_leg_diagnostics test_leg_config_schema test_driver_tap test_reply_history
      test_reply_history_threads test_sequence_outcome test_reply_sequencer test_run_watch
      test_run_id)
  foreach(name ${YAMABICO_ROS_UNIT_TESTS})
    yamabico_require_test_files(test/ros/unit/${name}.cpp)
    catkin_add_gtest(${name} test/ros/unit/${name}.cpp)
    target_include_directories(${name} PRIVATE ${YAMABICO_ROS_INCLUDES})
    target_link_libraries(${name} yamabico_leg_ros GTest::gtest_main)
  endforeach()
  target_link_libraries(test_ros_parameters yamabico_leg_config)
  target_link_libraries(test_leg_diagnostics yaml-cpp)
  foreach(name test_ros_units test_leg_diagnostics)
    target_compile_definitions(${name} PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
  add_dependencies(test_leg_config_schema ${PROJECT_NAME}_gencfg)

  # --- gtest nodes run by rostest against a leg_node with the simulator: the program in
  # test/ros/node/test_NAME.cpp, its launch file test/ros/launch/NAME.test.
  foreach(name services sequences odometry namespaces urdf_geometry driver_fault burst prediction
          joint_topic_driver joint_state_faults fast_clock diagnostics safety clock_jumps
          control_gap joint_clock_jumps reconfigure late_replies roboclaw_driver
          gyro_heading)
    yamabico_require_test_files(test/ros/launch/${name}.test test/ros/node/test_${name}.cpp)
    add_rostest_gtest(test_ros_${name} test/ros/launch/${name}.test test/ros/node/test_${name}.cpp)
    target_include_directories(test_ros_${name} PRIVATE ${YAMABICO_ROS_INCLUDES} test/ros/node)
    target_link_libraries(test_ros_${name} yamabico_leg_ros)
    target_compile_definitions(test_ros_${name} PRIVATE
      LEG_CMD_EXECUTABLE="$<TARGET_FILE:leg_cmd>"
      DEMO_BRAIN_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/demo_brain.py"
      PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(test_ros_${name} leg_node yamabico_leg_drivers leg_cmd)
  endforeach()
  # leg/sequence (doc/contract.md 7.4): the action.
  yamabico_require_test_files(test/ros/launch/sequence_action.test
                              test/ros/node/test_sequence_action.cpp)
  add_rostest_gtest(test_ros_sequence_action test/ros/launch/sequence_action.test
                    test/ros/node/test_sequence_action.cpp)
  target_include_directories(test_ros_sequence_action PRIVATE ${YAMABICO_ROS_INCLUDES}
                             test/ros/node)
  target_link_libraries(test_ros_sequence_action yamabico_leg_ros)
  add_dependencies(test_ros_sequence_action leg_node yamabico_leg_drivers)
  # leg_planner: the goal-to-rest accuracy of both styles through leg_node (ideal base, then a
  # motor lag: the same program with another launch file), goals in another frame, preemption, the
  # move_base action, bad goals.
  yamabico_require_test_files(test/ros/launch/planner.test test/ros/launch/planner_motor_lag.test
                              test/ros/node/test_planner.cpp)
  add_rostest_gtest(test_ros_planner test/ros/launch/planner.test test/ros/node/test_planner.cpp)
  target_include_directories(test_ros_planner PRIVATE ${YAMABICO_ROS_INCLUDES} test/ros/node
                             ${move_base_msgs_INCLUDE_DIRS})
  target_link_libraries(test_ros_planner yamabico_leg_ros)
  target_compile_definitions(test_ros_planner PRIVATE
    LEG_PLANNER_EXECUTABLE="$<TARGET_FILE:leg_planner>")
  add_dependencies(test_ros_planner leg_node yamabico_leg_drivers leg_planner)
  add_rostest(test/ros/launch/planner_motor_lag.test DEPENDENCIES test_ros_planner)
  # The world frame (doc/frames.md "Frames"): world_frame with updates, initialpose and a goal of
  # leg_planner; world_from_tf with the test as the localizer (the same program, two launch files).
  yamabico_require_test_files(test/ros/launch/world_frame.test test/ros/launch/world_from_tf.test
                              test/ros/node/test_world_frame.cpp)
  add_rostest_gtest(test_ros_world_frame test/ros/launch/world_frame.test
                    test/ros/node/test_world_frame.cpp)
  target_include_directories(test_ros_world_frame PRIVATE ${YAMABICO_ROS_INCLUDES} test/ros/node
                             ${move_base_msgs_INCLUDE_DIRS})
  target_link_libraries(test_ros_world_frame yamabico_leg_ros)
  add_dependencies(test_ros_world_frame leg_node yamabico_leg_drivers leg_planner)
  add_rostest(test/ros/launch/world_from_tf.test DEPENDENCIES test_ros_world_frame)
  # Two LegNodelets in one nodelet manager.
  yamabico_require_test_files(test/ros/launch/nodelets.test test/ros/node/test_nodelets.cpp)
  add_rostest_gtest(test_ros_nodelets test/ros/launch/nodelets.test test/ros/node/test_nodelets.cpp)
  target_include_directories(test_ros_nodelets PRIVATE ${YAMABICO_ROS_INCLUDES} test/ros/node
                             ${nodelet_INCLUDE_DIRS})
  target_link_libraries(test_ros_nodelets yamabico_leg_ros)
  add_dependencies(test_ros_nodelets yamabico_leg_nodelet yamabico_leg_drivers)

  # --- rostests whose test node is a python script: rviz under Xvfb renders the demo
  # (test/ros/python/rviz_screenshot.py); the panel in rviz under Xvfb, driven by xdotool against
  # leg_node with the simulator; leg_teleop in tmux.
  yamabico_require_test_files(test/ros/launch/rviz_screenshot.test
                              test/ros/python/rviz_screenshot.py
                              test/rviz/leg_panel.test test/rviz/leg_panel_xdotool.py
                              test/tools/leg_teleop.test)
  add_rostest(test/ros/launch/rviz_screenshot.test DEPENDENCIES leg_node yamabico_leg_drivers)
  # rviz's views: the planned path only while it runs, the follow view (screenshots).
  yamabico_require_test_files(test/ros/launch/rviz_views.test test/ros/python/test_rviz_views.py)
  add_rostest(test/ros/launch/rviz_views.test DEPENDENCIES leg_node leg_planner yamabico_leg_drivers)
  # leg_cmd interrupted: its own commands ended, another client's untouched.
  yamabico_require_test_files(test/ros/launch/leg_cmd_interrupt.test
                              test/ros/python/test_leg_cmd_interrupt.py)
  add_rostest(test/ros/launch/leg_cmd_interrupt.test
              DEPENDENCIES leg_node leg_cmd yamabico_leg_drivers)
  # leg_planner/predicted_path cleared however a goal ends.
  yamabico_require_test_files(test/ros/launch/planner_path.test
                              test/ros/python/test_planner_path.py)
  add_rostest(test/ros/launch/planner_path.test
              DEPENDENCIES leg_node leg_planner yamabico_leg_drivers)
  add_rostest(test/rviz/leg_panel.test DEPENDENCIES leg_node yamabico_leg_drivers yamabico_leg_rviz)
  add_rostest(test/tools/leg_teleop.test DEPENDENCIES leg_teleop leg_node)
  # The board drivers on scripts/board_emulator (test/ros/python/test_board_driver.py runs the
  # emulator; each .test picks a board and a scenario).
  yamabico_require_test_files(test/ros/python/test_board_driver.py test/ros/python/board_harness.py
                              scripts/board_emulator)
  foreach(name board_sequences_roboclaw board_sequences_more_roboclaw board_sequences_odrive
          board_sequences_more_odrive board_wrap_roboclaw board_bad_line_roboclaw
          board_bad_line_odrive board_unplug_roboclaw board_unplug_odrive board_reset_roboclaw
          board_reset_odrive board_start_roboclaw board_missing_counts board_signals_roboclaw
          board_signals_odrive board_motion_end_roboclaw)
    yamabico_require_test_files(test/ros/launch/${name}.test)
    add_rostest(test/ros/launch/${name}.test DEPENDENCIES leg_node yamabico_leg_drivers)
  endforeach()

  # --- Python checks with their own master (test/ros/python), leg_node as a child: signals sent to
  # it, its VmRSS read, its master killed; every wait bounded. Counted by scripts/test from their
  # JUnit files.
  set(YAMABICO_LEG_NODE "${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/leg_node")
  set(YAMABICO_DEFAULT_YAML "${CMAKE_CURRENT_SOURCE_DIR}/config/default.yaml")
  set(YAMABICO_PYTHON_TESTS "${CMAKE_CURRENT_SOURCE_DIR}/test/ros/python")
  yamabico_require_test_files(test/ros/python/node_harness.py)
  # Shutdown, every ending and sizes (doc/contract.md 8); shutdown with active goals;
  # ~master_check_period: the
  # master_watch thread with the default, none with 0, -1 refused.
  foreach(name shutdown endings sizes sequence_shutdown master_check_period)
    yamabico_require_test_files(test/ros/python/test_${name}.py)
    catkin_run_tests_target(ros ${name} ${name}.xml
      COMMAND "${PYTHON_EXECUTABLE} ${YAMABICO_PYTHON_TESTS}/test_${name}.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/${name}.xml ${YAMABICO_LEG_NODE} ${YAMABICO_DEFAULT_YAML}"
      DEPENDENCIES leg_node yamabico_leg_drivers ${PROJECT_NAME}_generate_messages)
  endforeach()
  # leg_calibrate (doc/calibration.md "Measured"): UMBmark on the simulator with radius and tread
  # errors, again with the YAML it wrote: E_max,syst at least 10 times smaller.
  yamabico_require_test_files(test/ros/python/test_calibrate.py)
  catkin_run_tests_target(ros calibrate calibrate.xml
    COMMAND "${PYTHON_EXECUTABLE} ${YAMABICO_PYTHON_TESTS}/test_calibrate.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/calibrate.xml ${YAMABICO_LEG_NODE} ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/leg_calibrate ${YAMABICO_DEFAULT_YAML}"
    DEPENDENCIES leg_node leg_calibrate yamabico_leg_drivers ${PROJECT_NAME}_generate_messages)
  # Master restart (doc/contract.md 8): the script runs its own master (rostest's cannot be
  # killed safely), kills it with SIGKILL and restarts it on the same port.
  yamabico_require_test_files(test/ros/python/test_master_restart.py)
  catkin_run_tests_target(ros master_restart master_restart.xml
    COMMAND "${PYTHON_EXECUTABLE} ${YAMABICO_PYTHON_TESTS}/test_master_restart.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/master_restart.xml ${YAMABICO_LEG_NODE} ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/leg_cmd ${YAMABICO_DEFAULT_YAML}"
    DEPENDENCIES leg_node leg_cmd yamabico_leg_drivers ${PROJECT_NAME}_generate_messages)
  # leg_node killed under a goal: the goal ABORTED.
  yamabico_require_test_files(test/ros/python/test_planner_leg_lost.py)
  catkin_run_tests_target(ros planner_leg_lost planner_leg_lost.xml
    COMMAND "${PYTHON_EXECUTABLE} ${YAMABICO_PYTHON_TESTS}/test_planner_leg_lost.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/planner_leg_lost.xml ${YAMABICO_LEG_NODE} ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/leg_planner ${YAMABICO_DEFAULT_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/config/planner.yaml"
    DEPENDENCIES leg_node leg_planner yamabico_leg_drivers ${PROJECT_NAME}_generate_messages)
  # Many hosts (doc/multi_robot.md "Hosts and namespaces"): the master, leg_node and a client in
  # three network namespaces joined by a bridge (needs root: without it the test fails saying so).
  yamabico_require_test_files(test/ros/python/test_multi_host.py)
  catkin_run_tests_target(ros multi_host multi_host.xml
    COMMAND "${PYTHON_EXECUTABLE} ${YAMABICO_PYTHON_TESTS}/test_multi_host.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/multi_host.xml ${YAMABICO_LEG_NODE} ${YAMABICO_DEFAULT_YAML}"
    DEPENDENCIES leg_node yamabico_leg_drivers ${PROJECT_NAME}_generate_messages)
  # bench/soak.py in short (bench/README.md "Soak"): 1000 commands, every reply checked, odometry
  # against ground truth.
  yamabico_require_test_files(bench/soak.py)
  catkin_run_tests_target(ros soak_short soak_short.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/soak.py ${YAMABICO_LEG_NODE} ${YAMABICO_DEFAULT_YAML} ${CMAKE_BINARY_DIR}/soak_short --commands 1000 --min-sim-hours 0 --junit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/soak_short.xml"
    DEPENDENCIES leg_node yamabico_leg_drivers ${PROJECT_NAME}_generate_messages)

  # --- Build and install checks.
  # The core includes nothing of ROS (doc/testing.md "Build checks"): every core file is
  # preprocessed with the core's include directories and each header it pulls in is checked
  # against the installed ROS packages (ROS headers live in /usr/include on Debian, so include
  # directories alone cannot keep them out).
  yamabico_require_test_files(test/build/check_core_ros_free.sh)
  # (Lists joined by ':': a ';' would split the command.)
  string(REPLACE ";" ":" YAMABICO_ROS_PACKAGE_LIST
         "${YAMABICO_ROS_COMPONENTS};${catkin_ALL_FOUND_COMPONENTS};message_generation;catkin")
  # The devel space's include directory holds the generated messages, which are ROS too.
  # catkin_INCLUDE_DIRS carries Eigen's directory too (tf2's exports): not ROS, taken out.
  set(YAMABICO_ROS_INCLUDE_DIRS ${catkin_INCLUDE_DIRS}
      ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  list(REMOVE_ITEM YAMABICO_ROS_INCLUDE_DIRS ${EIGEN3_INCLUDE_DIR} ${EIGEN3_INCLUDE_DIRS})
  string(REPLACE ";" ":" YAMABICO_ROS_INCLUDE_LIST "${YAMABICO_ROS_INCLUDE_DIRS}")
  catkin_run_tests_target(build core_ros_free core_ros_free.xml
    COMMAND "bash ${CMAKE_CURRENT_SOURCE_DIR}/test/build/check_core_ros_free.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/core_ros_free.xml ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} '$<JOIN:$<TARGET_PROPERTY:yamabico_leg_core,INCLUDE_DIRECTORIES>,:>' '${YAMABICO_ROS_PACKAGE_LIST}' '${YAMABICO_ROS_INCLUDE_LIST}'")
  # Every cross-reference resolves (a doc section cited by number or by title, a markdown link or
  # anchor), in every text file of the package, found at run time (doc/testing.md "Build checks").
  yamabico_require_test_files(test/build/check_doc_refs.py)
  catkin_run_tests_target(build doc_refs doc_refs.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/build/check_doc_refs.py ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/doc_refs.xml ${CMAKE_CURRENT_SOURCE_DIR}")
  # No file over 600 lines and no function over 80 lines in src, include, test, bench and scripts
  # (scripts/code_sizes.py; doc/testing.md "Build checks").
  yamabico_require_test_files(test/build/check_code_sizes.sh scripts/code_sizes.py)
  catkin_run_tests_target(build code_sizes code_sizes.xml
    COMMAND "bash ${CMAKE_CURRENT_SOURCE_DIR}/test/build/check_code_sizes.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/code_sizes.xml ${CMAKE_CURRENT_SOURCE_DIR} 600 80")
  # catkin_lint -W1 finds no error and no warning in CMakeLists.txt and package.xml.
  yamabico_require_test_files(test/build/check_catkin_lint.sh)
  catkin_run_tests_target(build catkin_lint catkin_lint.xml
    COMMAND "bash ${CMAKE_CURRENT_SOURCE_DIR}/test/build/check_catkin_lint.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/catkin_lint.xml ${CMAKE_CURRENT_SOURCE_DIR}")
  # The files generated from the parameter schema (cfg/Leg.cfg, runtime_settings.h,
  # parameter_defaults.h, doc/parameters.md's tables) equal what scripts/gen_parameters.py writes.
  yamabico_require_test_files(test/build/check_generated_parameters.sh)
  catkin_run_tests_target(build generated_parameters generated_parameters.xml
    COMMAND "bash ${CMAKE_CURRENT_SOURCE_DIR}/test/build/check_generated_parameters.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/generated_parameters.xml ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:parameter_schema_json>"
    DEPENDENCIES parameter_schema_json)
  # The install space runs on its own: installs the build into a temporary prefix and, with only
  # its setup.bash sourced and the source and build trees hidden, starts every installed program,
  # each launch file with its defaults, the driver plugins, the nodelet and (under Xvfb) the rviz
  # panel from it (test/install/test_install_space.sh lists the checks).
  yamabico_require_test_files(test/install/test_install_space.sh
                              test/install/install_space_checks.sh scripts/panel_screenshot.py)
  get_filename_component(YAMABICO_REAL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} REALPATH)
  catkin_run_tests_target(install install_space install_space.xml
    COMMAND "bash ${CMAKE_CURRENT_SOURCE_DIR}/test/install/test_install_space.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/install_space.xml ${CMAKE_BINARY_DIR} ${CATKIN_DEVEL_PREFIX} ${CMAKE_INSTALL_PREFIX} ${YAMABICO_REAL_SOURCE_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CATKIN_DEVEL_PREFIX} ${CMAKE_INSTALL_PREFIX}"
    DEPENDENCIES yamabico_leg_core yamabico_leg_boards yamabico_leg_config yamabico_leg_planner
                 yamabico_leg_ros yamabico_leg_drivers yamabico_leg_nodelet yamabico_leg_rviz
                 leg_node leg_cmd leg_plan leg_teleop leg_planner ${PROJECT_NAME}_generate_messages)
endif()
