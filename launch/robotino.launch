<!-- tag_amcl on a real FESTO Robotino: S300 scan, the Robotino driver's
     odometry (tf odom -> base_link), a Logitech C920 (usb_cam or any driver
     publishing image_raw + camera_info).
       roslaunch tag_amcl robotino.launch map_file:=/path/map.yaml tag_map:=/path/tags.yaml
         [scan:=/scan] [image:=/usb_cam/image_raw]
         [image_transport:=raw|compressed] [mounts:=false] [rviz:=true]
     Start the drivers yourself (robotino_node, sick_s300, usb_cam with
     camera_frame_id:=camera_optical_frame); this file starts the mounts' static
     tf (config/robotino_mounts.yaml: measure and edit them, or mounts:=false when
     a URDF / robot_state_publisher already publishes them), tag_localizer_node
     and tag_amcl_node. The camera must be calibrated (its camera_info): see
     README "Running on a Robotino". -->
<launch>
  <arg name="map_file" doc="map_server YAML of the factory map"/>
  <arg name="tag_map" doc="tag map (config/tags/*.yaml format) of the same map"/>
  <arg name="scan" default="scan" doc="the S300's LaserScan topic"/>
  <arg name="image" default="usb_cam/image_raw"
       doc="the C920's image topic; its camera_info is the sibling topic (usb_cam/camera_info)"/>
  <arg name="image_transport" default="raw" doc="raw, or compressed (subscribes image/compressed)"/>
  <arg name="mounts" default="true" doc="publish config/robotino_mounts.yaml as static tf"/>
  <arg name="mounts_file" default="$(find tag_amcl)/config/robotino_mounts.yaml"/>
  <arg name="localizer_params" default="$(find tag_amcl)/config/robotino.yaml"/>
  <arg name="tag_params" default="$(find tag_amcl)/config/tag_localizer.yaml"/>
  <arg name="use_sim_time" default="false"
       doc="true sets /use_sim_time (drivers replaced by a bag played with --clock); false leaves it as it is, so a simulator on sim time keeps it"/>
  <arg name="rviz" default="false"/>

  <param if="$(arg use_sim_time)" name="use_sim_time" value="true"/>
  <node if="$(arg mounts)" pkg="tag_amcl" type="tag_amcl_sensor_mounts" name="sensor_mounts" output="screen"
        required="true">
    <rosparam file="$(arg mounts_file)" command="load"/>
  </node>
  <node pkg="tag_amcl" type="tag_localizer_node" name="tag_localizer" output="screen" required="true">
    <rosparam file="$(arg tag_params)" command="load"/>
    <param name="tag_map" value="$(arg tag_map)"/>
    <param name="image_transport" value="$(arg image_transport)"/>
    <remap from="image" to="$(arg image)"/>
  </node>
  <node pkg="tag_amcl" type="tag_amcl_node" name="tag_amcl" output="screen" required="true">
    <rosparam file="$(arg localizer_params)" command="load"/>
    <param name="map_file" value="$(arg map_file)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>
  <include if="$(arg rviz)" file="$(find tag_amcl)/launch/rviz.launch"/>
</launch>
