cmake_minimum_required(VERSION 3.10)
project(tbnpb_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(ROS_DEPS roscpp actionlib tf2_ros tf2_geometry_msgs geometry_msgs sensor_msgs trajectory_msgs std_msgs std_srvs
             diagnostic_updater tbnpb_core tbnpb_msgs tbnpb_common)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED urdfdom)
find_package(OpenMP REQUIRED)
find_package(Eigen3 REQUIRED)
# the shared URDF kinematics (KDL), ROS-free, for the geometric baseline
find_package(tbnpb_kinematics REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_control_core tbnpb_control_ros
  CATKIN_DEPENDS ${ROS_DEPS})

# libtbnpb_control_core: the tool-tip optimiser over a TBNPB model (libtbnpb_core) and the
# geometric baseline (tbnpb_kinematics); no ROS: it links libtbnpb_core (tbnpb_core), tbnpb_kinematics and OpenMP only.
add_library(tbnpb_control_core src/optimizer.cpp src/geometric_model.cpp src/safety.cpp src/tip_solver.cpp)
target_include_directories(tbnpb_control_core PUBLIC include)
target_include_directories(tbnpb_control_core SYSTEM PUBLIC ${tbnpb_kinematics_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_include_directories(tbnpb_control_core SYSTEM PUBLIC ${tbnpb_core_INCLUDE_DIRS})
target_link_libraries(tbnpb_control_core PUBLIC ${tbnpb_core_LIBRARIES} ${tbnpb_kinematics_LIBRARIES} OpenMP::OpenMP_CXX)
target_compile_options(tbnpb_control_core PRIVATE -Wall -Wextra)

# libtbnpb_control_ros: the ReachToolTip action server (ToolTipController), its parameters
# (ControllerOptions), and its 18-line main.
add_library(tbnpb_control_ros src/tool_tip_controller.cpp src/controller_options.cpp)
target_include_directories(tbnpb_control_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${URDFDOM_INCLUDE_DIRS})
target_link_libraries(tbnpb_control_ros PUBLIC tbnpb_control_core ${catkin_LIBRARIES} ${URDFDOM_LIBRARIES})
target_compile_options(tbnpb_control_ros PRIVATE -Wall -Wextra)
add_dependencies(tbnpb_control_ros ${catkin_EXPORTED_TARGETS})

add_executable(tool_tip_controller src/tool_tip_controller_main.cpp)
target_link_libraries(tool_tip_controller tbnpb_control_ros)
target_compile_options(tool_tip_controller PRIVATE -Wall -Wextra)

add_executable(bench_control bench/bench_control.cpp)
target_link_libraries(bench_control tbnpb_control_core)
# the analytic PR2 as the dataset's arm (tbnpb_core's and tbnpb_kinematics' test support, header only)
target_include_directories(bench_control SYSTEM PRIVATE ${tbnpb_core_SOURCE_PREFIX}/test/include
                           ${tbnpb_kinematics_SOURCE_PREFIX}/test/include)
target_compile_options(bench_control PRIVATE -Wall -Wextra)

install(TARGETS tbnpb_control_core tbnpb_control_ros tool_tip_controller bench_control
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES bench/torch_reference.py DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
catkin_install_python(PROGRAMS scripts/bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_control_optimizer_test test/optimizer_test.cpp)
  target_link_libraries(tbnpb_control_optimizer_test tbnpb_control_core)
  target_compile_options(tbnpb_control_optimizer_test PRIVATE -Wall -Wextra)
  # the node's parameters without a master (from XmlRpc structs)
  catkin_add_gtest(tbnpb_control_options_test test/controller_options_test.cpp)
  target_link_libraries(tbnpb_control_options_test tbnpb_control_ros)
  target_compile_options(tbnpb_control_options_test PRIVATE -Wall -Wextra)
  catkin_add_gtest(tbnpb_control_safety_test test/safety_test.cpp)
  target_link_libraries(tbnpb_control_safety_test tbnpb_control_core)
  target_compile_options(tbnpb_control_safety_test PRIVATE -Wall -Wextra)
  # The geometric model's test checks the PR2 against the analytic arm (tbnpb_kinematics' test
  # support, header only) and the MusashiLarm against the KDL tree kinematics, on the robots'
  # URDFs (tbnpb_description is a test dependency).
  find_package(tbnpb_description REQUIRED)
  catkin_add_gtest(tbnpb_control_geometric_test test/geometric_model_test.cpp)
  target_include_directories(tbnpb_control_geometric_test SYSTEM PRIVATE
                             ${tbnpb_kinematics_SOURCE_PREFIX}/test/include)
  target_link_libraries(tbnpb_control_geometric_test tbnpb_control_core)
  target_compile_options(tbnpb_control_geometric_test PRIVATE -Wall -Wextra)
  target_compile_definitions(tbnpb_control_geometric_test PRIVATE
                             TBNPB_TEST_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/pr2_arm.urdf"
                             TBNPB_MUSASHI_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/musashi_larm.urdf")
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)

  # A model of the simulator's duster (l 0.5 m, phi 30 deg) around its initial posture, made
  # with tbnpb_learning's tools, for the rostest on the simulator.
  set(TD ${PROJECT_BINARY_DIR}/test_data)
  set(LEARN ${CATKIN_DEVEL_PREFIX}/lib/tbnpb_learning)
  add_custom_command(
    OUTPUT ${TD}/controller_test.tbnpb
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TD}
    COMMAND ${LEARN}/make_kinematic_dataset --urdf ${tbnpb_description_SOURCE_PREFIX}/urdf/pr2_arm.urdf
            --out ${TD}/controller_test.bag --l 0.5 --phi 30 --per-state 3000
            --centre 0.08,0.114,0.629,-0.341,-0.757,-1.755,0.041 --spread 0.35 --seed 4
    COMMAND ${LEARN}/train --data ${TD}/controller_test.bag --out ${TD}/controller_test.tbnpb --epochs 300
            --hidden-units 64 --hidden-layers 3 --lr 3e-3 --batch 100 --quiet
    DEPENDS make_kinematic_dataset train ${tbnpb_description_SOURCE_PREFIX}/urdf/pr2_arm.urdf)
  # A model of the MusashiLarm with the duster (l 0.5 m, phi 0 and 30 deg, psi 0) on its geometric
  # model (wrist at 0) within +-0.35 rad of the working posture, made with the same tool as the
  # PR2's, for tbnpb_test's musashi_perception.test: the learning node and the controller need a
  # model file even where the test runs the geometric baseline.
  set(MUSASHI_JOINTS l_shoulder_p_joint,l_shoulder_r_joint,l_shoulder_y_joint,l_elbow_p_joint,l_elbow_y_joint)
  add_custom_command(
    OUTPUT ${TD}/musashi_test.tbnpb
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TD}
    COMMAND ${LEARN}/make_kinematic_dataset --urdf ${tbnpb_description_SOURCE_PREFIX}/urdf/musashi_larm.urdf
            --joints ${MUSASHI_JOINTS} --tool-frame l_hand_tool_frame --centre -0.6,0.15,0,-0.9,0 --spread 0.35
            --l 0.5 --phi 0,30 --per-state 1500 --seed 4 --out ${TD}/musashi_test.bag
    COMMAND ${LEARN}/train --data ${TD}/musashi_test.bag --out ${TD}/musashi_test.tbnpb --epochs 300
            --hidden-units 64 --hidden-layers 3 --lr 3e-3 --batch 100 --quiet
    DEPENDS make_kinematic_dataset train ${tbnpb_description_SOURCE_PREFIX}/urdf/musashi_larm.urdf)
  add_custom_target(tbnpb_control_test_data DEPENDS ${TD}/controller_test.tbnpb ${TD}/musashi_test.tbnpb)
  add_dependencies(tests tbnpb_control_test_data)
  find_package(rostest REQUIRED)
  add_rostest(test/controller.test ARGS test_data:=${TD} DEPENDENCIES tbnpb_control_test_data)
endif()
