cmake_minimum_required(VERSION 3.10)
project(yamabico_leg)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES yamabico_leg_core
)

# ---------------------------------------------------------------------------------------------
# Core: ROS-free (the standard library and Eigen only).
add_library(yamabico_leg_core
  src/core/leg_status.cpp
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
# Tools without ROS.
add_library(yamabico_leg_config src/tools/leg_config.cpp)
target_include_directories(yamabico_leg_config PUBLIC include)
target_link_libraries(yamabico_leg_config yamabico_leg_core yaml-cpp)

add_executable(leg_plan src/tools/leg_plan.cpp)
target_link_libraries(leg_plan yamabico_leg_config yamabico_leg_core CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS leg_plan RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/plot_leg_plan.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests.
if(CATKIN_ENABLE_TESTING)
  set(YAMABICO_CORE_TESTS
    test_leg_status
    test_command_parser
    test_path_integration
    test_odometry
    test_kinematic_simulator
    test_transient_profiler
    test_leg_engine
    test_paper_examples
  )
  foreach(name ${YAMABICO_CORE_TESTS})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/core/${name}.cpp)
      catkin_add_gtest(${name} test/core/${name}.cpp)
      target_link_libraries(${name} yamabico_leg_core)
    endif()
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_leg_plan.cpp)
    catkin_add_gtest(test_leg_plan test/tools/test_leg_plan.cpp)
    target_link_libraries(test_leg_plan yamabico_leg_config yamabico_leg_core)
    target_compile_definitions(test_leg_plan PRIVATE
      LEG_PLAN_EXECUTABLE="$<TARGET_FILE:leg_plan>"
      PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(test_leg_plan leg_plan)
  endif()
endif()
