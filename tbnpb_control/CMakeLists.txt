cmake_minimum_required(VERSION 3.10)
project(tbnpb_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS tbnpb_learning tbnpb_msgs)
find_package(OpenMP REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_control_core
  CATKIN_DEPENDS tbnpb_learning tbnpb_msgs)

# libtbnpb_control_core: the tool-tip optimiser over a TBNPB model (libtbnpb_core), no ROS.
add_library(tbnpb_control_core src/optimizer.cpp)
target_include_directories(tbnpb_control_core PUBLIC include)
target_include_directories(tbnpb_control_core SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(tbnpb_control_core ${catkin_LIBRARIES} OpenMP::OpenMP_CXX)
target_compile_options(tbnpb_control_core PRIVATE -Wall -Wextra)
add_dependencies(tbnpb_control_core ${catkin_EXPORTED_TARGETS})

add_executable(bench_control bench/bench_control.cpp)
target_link_libraries(bench_control tbnpb_control_core)
target_compile_options(bench_control PRIVATE -Wall -Wextra)

install(TARGETS tbnpb_control_core bench_control
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES bench/torch_reference.py DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
catkin_install_python(PROGRAMS scripts/bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_control_optimizer_test test/optimizer_test.cpp)
  target_link_libraries(tbnpb_control_optimizer_test tbnpb_control_core)
  target_compile_options(tbnpb_control_optimizer_test PRIVATE -Wall -Wextra)
endif()
