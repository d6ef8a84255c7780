# The ROS side of the MusashiLarm's low level (included from tbnpb_sim/CMakeLists.txt):
#   musashi_muscle_conversion  the joint-muscle mapping as a service (links tbnpb_sim_core)
#   musashi_bridge             JointTrajectory -> LCM muscle commands, LCM muscle states -> ROS
#   musashi_conversion_bench   calls/s of the service through ROS, and the in-process convert()
# The bridge needs nothing of the core: its ROS-free part (safe LCM decoding, state checks, the
# linear trajectory) is the small library tbnpb_sim_musashi_lcm, unit-tested without a master.

add_library(tbnpb_sim_musashi_lcm src/musashi_lcm.cpp)
target_include_directories(tbnpb_sim_musashi_lcm PUBLIC include)
# the generated tbnpb_lcm headers are in the devel include space (catkin_INCLUDE_DIRS)
target_include_directories(tbnpb_sim_musashi_lcm SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS})
target_compile_options(tbnpb_sim_musashi_lcm PRIVATE -Wall -Wextra)
add_dependencies(tbnpb_sim_musashi_lcm ${catkin_EXPORTED_TARGETS})

add_executable(musashi_bridge src/musashi_bridge_node.cpp)
target_include_directories(musashi_bridge SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS}
                           ${URDFDOM_INCLUDE_DIRS})
target_link_libraries(musashi_bridge tbnpb_sim_musashi_lcm ${catkin_LIBRARIES} ${LCM_LIBRARIES} ${URDFDOM_LIBRARIES})
target_compile_options(musashi_bridge PRIVATE -Wall -Wextra)
add_dependencies(musashi_bridge ${catkin_EXPORTED_TARGETS})

add_executable(musashi_muscle_conversion src/musashi_muscle_conversion_node.cpp)
target_include_directories(musashi_muscle_conversion SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(musashi_muscle_conversion tbnpb_sim_core ${catkin_LIBRARIES})
target_compile_options(musashi_muscle_conversion PRIVATE -Wall -Wextra)
add_dependencies(musashi_muscle_conversion ${catkin_EXPORTED_TARGETS})

add_executable(musashi_conversion_bench bench/musashi_conversion_bench.cpp)
target_include_directories(musashi_conversion_bench SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(musashi_conversion_bench tbnpb_sim_core ${catkin_LIBRARIES})
target_compile_options(musashi_conversion_bench PRIVATE -Wall -Wextra)
add_dependencies(musashi_conversion_bench ${catkin_EXPORTED_TARGETS})

install(TARGETS tbnpb_sim_musashi_lcm musashi_bridge musashi_muscle_conversion musashi_conversion_bench
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_sim_musashi_lcm_test test/musashi_lcm_test.cpp)
  target_link_libraries(tbnpb_sim_musashi_lcm_test tbnpb_sim_musashi_lcm)
  target_compile_options(tbnpb_sim_musashi_lcm_test PRIVATE -Wall -Wextra)
  add_dependencies(tbnpb_sim_musashi_lcm_test ${catkin_EXPORTED_TARGETS})

  # The graph on simulated time, headless: simulator, conversion, bridge; bad input and a restart.
  # (find_package(rostest) is in CMakeLists.txt's own testing block, which comes after this file:
  # found here too so that add_rostest exists.)
  find_package(rostest REQUIRED)
  add_rostest(test/musashi_graph.test DEPENDENCIES musashi_sim musashi_bridge musashi_muscle_conversion)
  add_rostest(test/musashi_diagnostics.test
              DEPENDENCIES musashi_sim musashi_bridge musashi_muscle_conversion musashi_geometric_sim)
  # Lock step: the simulator waits for the nodes, the bridge commands step by step.
  add_rostest(test/musashi_lock_step.test DEPENDENCIES musashi_sim musashi_bridge musashi_muscle_conversion)
endif()
