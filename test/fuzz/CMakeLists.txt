# libFuzzer harnesses (issue 14, item 2): a separate clang project, not part
# of the catkin build. It compiles the core and the few ROS-shell sources the
# parsers need with ASan + UBSan, generates the package's message headers with
# gencpp, and links Debian's ROS libraries from /usr. Built and run by
# tools/fuzz_all.sh (build dir build/fuzz).
cmake_minimum_required(VERSION 3.10)
project(tag_amcl_fuzz CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzers need clang (CXX=clang++)")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(REPO ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML_CPP REQUIRED yaml-cpp)
pkg_check_modules(APRILTAG REQUIRED apriltag)
find_package(catkin REQUIRED COMPONENTS roscpp rosbag sensor_msgs geometry_msgs nav_msgs std_msgs
  tf2 tf2_msgs cv_bridge)

# Any UB stops the run (a finding), as an ASan error does.
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${SAN} -fsanitize=fuzzer-no-link -ffp-contract=off -Wno-unused-parameter)
add_link_options(${SAN})

# The package's own messages (catkin generates them in the normal build).
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(GLOB MSGS ${REPO}/msg/*.msg)
set(MSG_HEADERS "")
foreach(msg ${MSGS})
  get_filename_component(name ${msg} NAME_WE)
  set(out ${GEN}/tag_amcl/${name}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND /usr/bin/python3 /usr/lib/gencpp/gen_cpp.py ${msg} -Itag_amcl:${REPO}/msg
            -Istd_msgs:/usr/share/std_msgs/msg -Igeometry_msgs:/usr/share/geometry_msgs/msg
            -p tag_amcl -o ${GEN}/tag_amcl -e /usr/share/gencpp
    DEPENDS ${MSGS})
  list(APPEND MSG_HEADERS ${out})
endforeach()
add_custom_target(fuzz_messages DEPENDS ${MSG_HEADERS})

file(GLOB CORE_SOURCES ${REPO}/src/common/*.cpp ${REPO}/src/camera/*.cpp ${REPO}/src/map/*.cpp
  ${REPO}/src/filter/*.cpp ${REPO}/src/tags/*.cpp ${REPO}/src/features/*.cpp ${REPO}/src/sim/*.cpp)
set(ROS_SOURCES message_checks image_checks msg_conversion tag_msg_conversion param_reader localizer_node_params
  bag_localization landmark_plugin_params tag_localizer_node_params sim_msg_conversion sim_bag_writer)
foreach(s ${ROS_SOURCES})
  list(APPEND CORE_SOURCES ${REPO}/src/ros/${s}.cpp)
endforeach()
add_library(fuzz_core STATIC ${CORE_SOURCES} fuzz_support.cpp)
add_dependencies(fuzz_core fuzz_messages)
set_source_files_properties(${REPO}/src/filter/endpoint_term_sum_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
target_compile_definitions(fuzz_core PRIVATE TAG_AMCL_WITH_AVX2 TAG_AMCL_REPO="${REPO}")
target_include_directories(fuzz_core PUBLIC ${REPO}/include ${REPO}/test ${GEN} ${CMAKE_CURRENT_SOURCE_DIR}
  ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIRS} ${APRILTAG_INCLUDE_DIRS}
  ${catkin_INCLUDE_DIRS})
target_link_libraries(fuzz_core PUBLIC ${catkin_LIBRARIES} ${OpenCV_LIBS} PNG::PNG ${YAML_CPP_LIBRARIES}
  ${APRILTAG_LIBRARIES})

file(GLOB HARNESSES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
list(REMOVE_ITEM HARNESSES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
foreach(h ${HARNESSES})
  get_filename_component(name ${h} NAME_WE)
  add_executable(${name} ${h})
  target_link_libraries(${name} fuzz_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes the seed corpora (run by hand: build/fuzz/seed_maker <repo>).
add_executable(seed_maker seed_maker.cpp)
target_link_libraries(seed_maker fuzz_core)

# Every harness linked into one gtest that replays the committed corpora
# under ASan/UBSan (tools/fuzz_all.sh --replay); the catkin build has the
# same test without sanitizers (fuzz_corpus_test in `make test`).
find_package(GTest REQUIRED)
add_executable(fuzz_corpus_test corpus_replay_test.cpp ${HARNESSES})
target_compile_definitions(fuzz_corpus_test PRIVATE TAG_AMCL_FUZZ_REPLAY)
target_link_libraries(fuzz_corpus_test fuzz_core GTest::GTest)

# The regression tests of what the fuzzers found, built here too so that they
# run under the same sanitizers (the catkin build runs them in `make test`).
foreach(t unit/tags/tag_corner_refiner_test unit/ros/bag_localization_test unit/ros/message_checks_test
  unit/map/likelihood_field_test unit/filter/beam_endpoint_codes_test)
  get_filename_component(name ${t} NAME)
  add_executable(asan_${name} EXCLUDE_FROM_ALL ${REPO}/test/${t}.cpp)
  target_compile_definitions(asan_${name} PRIVATE TAG_AMCL_SOURCE_DIR="${REPO}")
  target_include_directories(asan_${name} PRIVATE ${REPO}/test ${REPO}/src)
  target_link_libraries(asan_${name} fuzz_core GTest::GTest)
endforeach()
