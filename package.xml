<?xml version="1.0"?>
<package format="2">
  <name>tag_amcl</name>
  <version>0.1.0</version>
  <description>
    Particle-filter localization (LiDAR + odometry) for indoor mobile robots, interface-compatible
    with ROS amcl, seeded and re-seeded from pairs of AprilTags with known map positions.
    Reference platform: FESTO Robotino (omnidirectional base, SICK S300, Logitech C920).
  </description>
  <maintainer email="tag-amcl-dev@example.com">tag_amcl developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>message_filters</depend>
  <depend>visualization_msgs</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>libpng-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>apriltag</depend>
  <depend>rviz</depend>
  <!-- No PCL here: only benchmarks/pcl_comparison_bench uses it, a benchmark-only dependency
       installed on request (make pcl-bench, or install_deps.sh with its pcl option); benchmarks/README.md,
       "PCL comparison", has the figures (ours is faster or equal, PCL would add ~230 packages). -->

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>python3-rospkg</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-pil</test_depend>

  <export>
    <rviz plugin="${prefix}/rviz_plugins.xml"/>
    <tag_amcl plugin="${prefix}/plugins.xml"/>
    <tag_amcl plugin="${prefix}/test/plugins/example_plugins.xml"/>
  </export>
</package>
