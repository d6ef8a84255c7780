cmake_minimum_required(VERSION 3.10)
project(tbnpb_kinematics)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS kdl_parser)
find_package(Eigen3 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED urdfdom)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_kinematics
  CATKIN_DEPENDS kdl_parser
  DEPENDS EIGEN3 orocos_kdl URDFDOM)

# libtbnpb_kinematics: the URDF's tree and chains through KDL, the rigid-tool rule. No ROS
# (kdl_parser itself links rosconsole, not roscpp).
add_library(tbnpb_kinematics src/tree_kinematics.cpp src/chain_kinematics.cpp)
target_include_directories(tbnpb_kinematics PUBLIC include)
target_include_directories(tbnpb_kinematics SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${URDFDOM_INCLUDE_DIRS}
                           ${orocos_kdl_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
target_link_libraries(tbnpb_kinematics PUBLIC ${URDFDOM_LIBRARIES} ${orocos_kdl_LIBRARIES} ${catkin_LIBRARIES})
target_compile_options(tbnpb_kinematics PRIVATE -Wall -Wextra)

# Test support, not installed: the analytic PR2 arm (header only), the oracle of the tests here
# and the reference arm of other packages' tests and benchmarks. Inside this workspace they use
# the target; its include directory is also ${tbnpb_kinematics_SOURCE_PREFIX}/test/include.
add_library(tbnpb_kinematics_pr2_oracle INTERFACE)
target_include_directories(tbnpb_kinematics_pr2_oracle INTERFACE test/include)
target_include_directories(tbnpb_kinematics_pr2_oracle SYSTEM INTERFACE ${EIGEN3_INCLUDE_DIRS})

# The robots' URDFs (tbnpb_description, a test dependency): the benchmark and the tests read them.
find_package(tbnpb_description REQUIRED)
set(TBNPB_URDF_DIR ${tbnpb_description_SOURCE_PREFIX}/urdf)

add_executable(bench_kinematics bench/bench_kinematics.cpp)
target_link_libraries(bench_kinematics tbnpb_kinematics tbnpb_kinematics_pr2_oracle)
target_compile_options(bench_kinematics PRIVATE -Wall -Wextra)
target_compile_definitions(bench_kinematics PRIVATE TBNPB_URDF_DIR="${TBNPB_URDF_DIR}")

install(TARGETS tbnpb_kinematics bench_kinematics
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_kinematics_test test/kinematics_test.cpp test/pr2_oracle_test.cpp)
  target_link_libraries(tbnpb_kinematics_test tbnpb_kinematics tbnpb_kinematics_pr2_oracle)
  target_compile_options(tbnpb_kinematics_test PRIVATE -Wall -Wextra)
  target_compile_definitions(tbnpb_kinematics_test PRIVATE TBNPB_URDF_DIR="${TBNPB_URDF_DIR}")
endif()
