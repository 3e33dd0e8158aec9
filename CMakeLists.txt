cmake_minimum_required(VERSION 3.10)
project(tag_amcl)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp rosbag std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs diagnostic_msgs
  diagnostic_updater tf2 tf2_ros tf2_geometry_msgs tf2_msgs message_filters message_generation
  rosgraph_msgs visualization_msgs image_transport cv_bridge pluginlib dynamic_reconfigure)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML_CPP REQUIRED yaml-cpp)
pkg_check_modules(APRILTAG REQUIRED apriltag)

file(GLOB MESSAGE_FILES RELATIVE ${PROJECT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
add_message_files(FILES ${MESSAGE_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# tag_amcl_node's live parameters (rqt_reconfigure): tag_amcl/TagAmclConfig.h.
generate_dynamic_reconfigure_options(cfg/TagAmcl.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tag_amcl_localization tag_amcl_perception tag_amcl_sim tag_amcl_localizer_ros tag_amcl_landmark_ros
            tag_amcl_ros
  CATKIN_DEPENDS roscpp std_msgs geometry_msgs nav_msgs sensor_msgs visualization_msgs message_runtime pluginlib
                 dynamic_reconfigure
  DEPENDS EIGEN3)

# Libraries, each a set of folders; a library depends only on those above it
# (docs/architecture.md; test/tools/test_layering.py checks the includes):
#   tag_amcl_localization  src/{common,map,filter}: the particle filter; no ROS, no OpenCV
#   tag_amcl_perception    src/{camera,tags,features}: cameras, AprilTags, landmarks (OpenCV, libapriltag)
#   tag_amcl_sim           src/{sim,experiments}: the simulator and the experiments, no ROS
#   tag_amcl_localizer_ros the filter node's ROS shell (LOCALIZER_ROS_NAMES)
#   tag_amcl_landmark_ros  the landmark plugin's ROS parts (parameters, rviz clouds)
#   tag_amcl_ros           the other ROS shells (tag localizer, simulator node, bags)
# tag_amcl_node links only the first and the fourth: no OpenCV, no simulator.
# Shared libraries record only what they use, so a program loads no more,
# and must name everything they use (a plugin missing a library would fail
# only when the node loads it).
set(CMAKE_SHARED_LINKER_FLAGS "${CMAKE_SHARED_LINKER_FLAGS} -Wl,--as-needed -Wl,--no-undefined")
set(CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS} -Wl,--as-needed")

file(GLOB LOCALIZATION_SOURCES CONFIGURE_DEPENDS src/common/*.cpp src/map/*.cpp src/filter/*.cpp)
add_library(tag_amcl_localization ${LOCALIZATION_SOURCES})
target_include_directories(tag_amcl_localization PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIRS})
target_link_libraries(tag_amcl_localization ${YAML_CPP_LIBRARIES} PNG::PNG)
# No fused multiply-add contraction: results must not depend on -march (same
# seed, same numbers) and the SIMD sensor loop must match the scalar one.
target_compile_options(tag_amcl_localization PRIVATE -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The AVX2 sensor loop is chosen at run time, so the build stays baseline x86-64.
  set_source_files_properties(src/filter/endpoint_term_sum_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  target_compile_definitions(tag_amcl_localization PRIVATE TAG_AMCL_WITH_AVX2)
endif()

file(GLOB PERCEPTION_SOURCES CONFIGURE_DEPENDS src/camera/*.cpp src/tags/*.cpp src/features/*.cpp)
add_library(tag_amcl_perception ${PERCEPTION_SOURCES})
target_include_directories(tag_amcl_perception PUBLIC ${OpenCV_INCLUDE_DIRS} ${APRILTAG_INCLUDE_DIRS})
target_link_libraries(tag_amcl_perception tag_amcl_localization opencv_core opencv_imgproc opencv_calib3d
  ${APRILTAG_LIBRARIES})
target_compile_options(tag_amcl_perception PRIVATE -ffp-contract=off)

file(GLOB SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp src/experiments/*.cpp)
add_library(tag_amcl_sim ${SIM_SOURCES})
target_link_libraries(tag_amcl_sim tag_amcl_perception ${OpenCV_LIBS})
target_compile_options(tag_amcl_sim PRIVATE -ffp-contract=off)

# ---------------------------------------------------------------------------
# ROS shells (src/ros), by name: the filter node's, the landmark plugin's, the rest.
set(LOCALIZER_ROS_NAMES localizer_node localizer_node_params config_values map_to_odom_stamps
  measurement_plugin_list message_checks msg_conversion param_reader pose_saver scan_fit_cloud scan_queue)
set(LANDMARK_ROS_NAMES landmark_clouds landmark_plugin_params)
foreach(part LOCALIZER LANDMARK)
  set(${part}_ROS_SOURCES "")
  foreach(name ${${part}_ROS_NAMES})
    list(APPEND ${part}_ROS_SOURCES src/ros/${name}.cpp)
  endforeach()
endforeach()
add_library(tag_amcl_localizer_ros ${LOCALIZER_ROS_SOURCES})
target_include_directories(tag_amcl_localizer_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(tag_amcl_localizer_ros tag_amcl_localization ${roscpp_LIBRARIES} ${tf2_ros_LIBRARIES}
  ${diagnostic_updater_LIBRARIES} ${dynamic_reconfigure_LIBRARIES} ${pluginlib_LIBRARIES})
add_dependencies(tag_amcl_localizer_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg
  ${catkin_EXPORTED_TARGETS})

add_library(tag_amcl_landmark_ros ${LANDMARK_ROS_SOURCES})
target_link_libraries(tag_amcl_landmark_ros tag_amcl_localizer_ros tag_amcl_perception)

file(GLOB ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
foreach(name ${LOCALIZER_ROS_NAMES} ${LANDMARK_ROS_NAMES})
  list(FILTER ROS_SOURCES EXCLUDE REGEX "/src/ros/${name}\\.cpp$")
endforeach()
add_library(tag_amcl_ros ${ROS_SOURCES})
target_include_directories(tag_amcl_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(tag_amcl_ros tag_amcl_landmark_ros tag_amcl_sim ${catkin_LIBRARIES})
add_dependencies(tag_amcl_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# Every src/nodes/<program>_main.cpp (the nodes' mains) and every
# src/apps/<program>_main.cpp (the experiment and tool programs) is one program.
file(GLOB PROGRAM_MAINS CONFIGURE_DEPENDS src/nodes/*_main.cpp src/apps/*_main.cpp)
set(PROGRAMS "")
foreach(main_source ${PROGRAM_MAINS})
  get_filename_component(main_name ${main_source} NAME_WE)
  string(REGEX REPLACE "_main$" "" program ${main_name})
  add_executable(${program} ${main_source})
  if(program STREQUAL "tag_amcl_node")
    target_link_libraries(${program} tag_amcl_localizer_ros)
  else()
    target_link_libraries(${program} tag_amcl_ros)
  endif()
  list(APPEND PROGRAMS ${program})
endforeach()

# ---------------------------------------------------------------------------
# Measurement plugins (pluginlib, base tag_amcl::MeasurementModel): ours in
# src/plugins (plugins.xml), the API's example in test/plugins
# (test/plugins/example_plugins.xml, built for the tests only), both exported
# in the source package.xml; the installed package.xml exports ours alone.
file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS src/plugins/*.cpp)
set(PLUGIN_LIBRARIES "")
if(PLUGIN_SOURCES)
  add_library(tag_amcl_plugins ${PLUGIN_SOURCES})
  target_link_libraries(tag_amcl_plugins tag_amcl_landmark_ros ${cv_bridge_LIBRARIES} ${image_transport_LIBRARIES})
  list(APPEND PLUGIN_LIBRARIES tag_amcl_plugins)
endif()
if(CATKIN_ENABLE_TESTING)
  add_library(tag_amcl_example_plugin test/plugins/example_measurement_model.cpp)
  target_link_libraries(tag_amcl_example_plugin tag_amcl_localizer_ros)
endif()

# ---------------------------------------------------------------------------
# Benchmarks (programs, not tests).
# Every benchmarks/<name>_bench.cpp is one program linked to the core (the
# ROS shells' too for what the nodes publish: the *_cloud(s)_bench programs).
file(GLOB BENCHMARK_SOURCES CONFIGURE_DEPENDS benchmarks/*_bench.cpp)
# pcl_comparison_bench needs PCL and is added below only when PCL is found.
list(FILTER BENCHMARK_SOURCES EXCLUDE REGEX "/pcl_comparison_bench\\.cpp$")
foreach(bench_source ${BENCHMARK_SOURCES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  if(bench_name MATCHES "_clouds?_bench$")
    target_link_libraries(${bench_name} tag_amcl_ros)
  else()
    target_link_libraries(${bench_name} tag_amcl_sim)
  endif()
endforeach()
# Our nearest-neighbour search, voxel cells and landmark clustering against
# PCL's (issue 15 item 8; benchmarks/README.md, "PCL comparison"). PCL is a
# benchmark-only dependency: not in package.xml, not installed by default
# (scripts/install_deps.sh --pcl, `make pcl-bench`); without it this target
# does not exist and nothing else changes.
find_package(PCL 1.10 QUIET COMPONENTS common kdtree search filters segmentation)
if(PCL_FOUND)
  add_executable(pcl_comparison_bench benchmarks/pcl_comparison_bench.cpp)
  target_include_directories(pcl_comparison_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(pcl_comparison_bench PRIVATE ${PCL_DEFINITIONS})
  # The association's Mahalanobis forms as the core computes them (no FMA contraction).
  target_compile_options(pcl_comparison_bench PRIVATE -ffp-contract=off)
  target_link_libraries(pcl_comparison_bench tag_amcl_sim ${PCL_LIBRARIES})
  message(STATUS "tag_amcl: PCL ${PCL_VERSION} found: pcl_comparison_bench is built")
else()
  message(STATUS "tag_amcl: PCL not found: pcl_comparison_bench is not built (make pcl-bench installs it)")
endif()

install(TARGETS tag_amcl_localization tag_amcl_perception tag_amcl_sim tag_amcl_localizer_ros tag_amcl_landmark_ros
  tag_amcl_ros ${PLUGIN_LIBRARIES} ${PROGRAMS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config maps scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS nodes/tag_amcl_play_bag DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The installed package.xml (catkin_package() installs the source one first;
# this replaces it) exports no test plugin: a production install must not
# list a class whose library it does not hold.
file(READ package.xml TAG_AMCL_PACKAGE_XML)
string(REGEX REPLACE "[ \t]*<tag_amcl plugin=\"[^\"]*test/plugins/[^\"]*\"/>\n" ""
       TAG_AMCL_INSTALLED_PACKAGE_XML "${TAG_AMCL_PACKAGE_XML}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/installed/package.xml "${TAG_AMCL_INSTALLED_PACKAGE_XML}")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/installed/package.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------
# Tests: every test/unit/**/*_test.cpp is one gtest binary (no ROS master);
# every test/ros/*.test is a rostest.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The tests find ../shared beside the repository itself, not beside the
  # workspace's folder of links to it (scripts/build.sh).
  get_filename_component(TAG_AMCL_REPOSITORY_DIR "${PROJECT_SOURCE_DIR}/package.xml" REALPATH)
  get_filename_component(TAG_AMCL_REPOSITORY_DIR "${TAG_AMCL_REPOSITORY_DIR}" DIRECTORY)
  # A unit test links the one library that holds what it includes (itself
  # and the test headers it includes): the lowest of localization,
  # perception, sim and the ROS shells that has every header it names; and
  # OpenCV itself when it includes OpenCV (a test comparing with it).
  function(tag_amcl_test_library test_source out_var)
    set(rank_localization 0)
    set(rank_perception 1)
    set(rank_sim 2)
    set(rank_ros 3)
    set(names tag_amcl_localization tag_amcl_perception tag_amcl_sim tag_amcl_ros)
    set(rank 0)
    set(libraries "")
    set(pending ${test_source})
    set(seen "")
    while(pending)
      list(POP_FRONT pending file_path)
      list(APPEND seen ${file_path})
      get_filename_component(file_dir ${file_path} DIRECTORY)
      file(STRINGS ${file_path} includes REGEX "^#include [<\"]")
      foreach(line ${includes})
        string(REGEX REPLACE "^#include [<\"]([^>\"]+)[>\"].*" "\\1" header "${line}")
        set(level -1)
        if(header MATCHES "^tag_amcl/(common|map|filter)/")
          set(level ${rank_localization})
        elseif(header MATCHES "^tag_amcl/(camera|tags|features)/")
          set(level ${rank_perception})
        elseif(header MATCHES "^tag_amcl/(sim|experiments)/")
          set(level ${rank_sim})
        elseif(header MATCHES "^(tag_amcl/(ros|plugins)/|tag_amcl/[A-Z]|ros/|rosbag/|sensor_msgs/|geometry_msgs/|nav_msgs/|tf2|tf2_msgs/)")
          set(level ${rank_ros})
        endif()
        if(header MATCHES "^opencv2/")
          set(libraries ${OpenCV_LIBS})
        endif()
        if(level GREATER rank)
          set(rank ${level})
        endif()
        # The test's own headers (beside it, or test/...): what they include counts too.
        foreach(candidate ${file_dir}/${header} ${PROJECT_SOURCE_DIR}/test/${header})
          if(EXISTS ${candidate} AND NOT IS_DIRECTORY ${candidate})
            list(FIND seen ${candidate} at)
            if(at EQUAL -1)
              list(APPEND pending ${candidate})
            endif()
          endif()
        endforeach()
      endforeach()
    endwhile()
    list(GET names ${rank} library)
    set(${out_var} ${library} ${libraries} PARENT_SCOPE)
  endfunction()

  file(GLOB_RECURSE UNIT_TESTS CONFIGURE_DEPENDS test/unit/*_test.cpp)
  foreach(test_source ${UNIT_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(${test_name} ${test_source})
    target_include_directories(${test_name} PRIVATE test src)
    tag_amcl_test_library(${test_source} test_libraries)
    target_link_libraries(${test_name} ${test_libraries})
    target_compile_definitions(${test_name} PRIVATE
      TAG_AMCL_SOURCE_DIR="${TAG_AMCL_REPOSITORY_DIR}")
  endforeach()

  # The fuzz harnesses (test/fuzz, built with clang by tools/fuzz_all.sh)
  # replay their committed corpora here, without libFuzzer: a few seconds.
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS test/fuzz/fuzz_*.cpp)
  catkin_add_gtest(fuzz_corpus_test test/fuzz/corpus_replay_test.cpp ${FUZZ_SOURCES})
  target_include_directories(fuzz_corpus_test PRIVATE test test/fuzz src)
  target_link_libraries(fuzz_corpus_test tag_amcl_ros)
  target_compile_definitions(fuzz_corpus_test PRIVATE TAG_AMCL_FUZZ_REPLAY
    TAG_AMCL_REPO="${PROJECT_SOURCE_DIR}")

  file(GLOB ROS_TEST_SOURCES CONFIGURE_DEPENDS test/ros/*_test.cpp)
  foreach(test_source ${ROS_TEST_SOURCES})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} EXCLUDE_FROM_ALL ${test_source})
    target_link_libraries(${test_name} tag_amcl_ros ${GTEST_LIBRARIES})
    target_include_directories(${test_name} PRIVATE test)
    add_dependencies(tests ${test_name})
  endforeach()
  file(GLOB ROS_TESTS CONFIGURE_DEPENDS test/ros/*.test)
  foreach(rostest_file ${ROS_TESTS})
    add_rostest(${rostest_file})
  endforeach()
endif()

# ---------------------------------------------------------------------------
# rviz plugins (rviz_plugins.xml): built only when rviz and Qt5 are there, so
# the package builds on a headless machine without them.
find_package(rviz QUIET)
find_package(Qt5 COMPONENTS Widgets QUIET)
if(rviz_FOUND AND Qt5Widgets_FOUND)
  # The headers are listed so that AUTOMOC finds their Q_OBJECT classes.
  file(GLOB RVIZ_SOURCES CONFIGURE_DEPENDS src/rviz/*.cpp include/tag_amcl/rviz/*.h)
  add_library(tag_amcl_rviz ${RVIZ_SOURCES})
  set_target_properties(tag_amcl_rviz PROPERTIES AUTOMOC ON)
  target_include_directories(tag_amcl_rviz PRIVATE include ${catkin_INCLUDE_DIRS} ${rviz_INCLUDE_DIRS})
  target_link_libraries(tag_amcl_rviz ${rviz_LIBRARIES} ${catkin_LIBRARIES} Qt5::Widgets)
  add_dependencies(tag_amcl_rviz ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
  install(TARGETS tag_amcl_rviz
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(FILES rviz_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  # The panel without rviz (test/rviz), for ThreadSanitizer
  # (scripts/sanitize.sh thread); built only when asked for.
  add_executable(localization_panel_probe EXCLUDE_FROM_ALL test/rviz/localization_panel_probe.cpp)
  target_include_directories(localization_panel_probe PRIVATE include ${catkin_INCLUDE_DIRS} ${rviz_INCLUDE_DIRS})
  target_link_libraries(localization_panel_probe tag_amcl_rviz ${rviz_LIBRARIES} ${catkin_LIBRARIES} Qt5::Widgets)
else()
  message(STATUS "tag_amcl: rviz or Qt5 Widgets not found, the rviz panel is not built")
endif()
