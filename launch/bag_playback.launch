<!-- tag_amcl on a recorded bag (a Robotino's, or one written by
     tag_amcl_sim_bag): rosbag play with clock, use_sim_time, the tag localizer
     and the localizer.
       roslaunch tag_amcl bag_playback.launch bag:=/path/run.bag map_file:=/path/map.yaml
         tag_map:=/path/tags.yaml [rate:=1.0] [start:=0] [tags:=true] [rviz:=true]
         [scan:=scan] [image:=camera/image_raw]
     The bag must hold tf (odom -> base_link) and tf_static (the sensor mounts),
     or set mounts:=true to publish config/robotino_mounts.yaml. Record one on
     the robot with:
       rosbag record /scan /tf /tf_static /usb_cam/image_raw/compressed /usb_cam/camera_info -->
<launch>
  <arg name="bag" doc="the bag file (a relative path: from the directory roslaunch is started in)"/>
  <arg name="map_file" doc="map_server YAML of the map"/>
  <arg name="tag_map" default="" doc="tag map (config/tags/*.yaml); needed when tags:=true"/>
  <arg name="rate" default="1.0" doc="rosbag play rate"/>
  <arg name="start" default="0" doc="s into the bag to start at"/>
  <arg name="tags" default="true" doc="run tag_localizer_node on the bag's images"/>
  <arg name="scan" default="scan"/>
  <arg name="image" default="camera/image_raw" doc="image topic in the bag (usb_cam/image_raw on a Robotino)"/>
  <arg name="image_transport" default="raw" doc="raw, or compressed when the bag has image/compressed"/>
  <arg name="mounts" default="false" doc="publish config/robotino_mounts.yaml (bag without tf_static)"/>
  <arg name="localizer_params" default="$(find tag_amcl)/config/robotino.yaml"/>
  <arg name="tag_params" default="$(find tag_amcl)/config/tag_localizer.yaml"/>
  <arg name="rviz" default="false"/>

  <param name="use_sim_time" value="true"/>
  <!-- The localizers subscribe before the first message: a short delay keeps
       the bag's start (its tf_static, the first scans) from being lost. A bag
       that cannot be played ends the launch with one line; once it has played
       through, the nodes stay up (inspect the result in rviz). -->
  <node pkg="tag_amcl" type="tag_amcl_play_bag" name="player" output="screen" required="true"
        args="$(arg bag) --clock --delay=2 --rate=$(arg rate) --start=$(arg start)"/>
  <node if="$(arg mounts)" pkg="tag_amcl" type="tag_amcl_sensor_mounts" name="sensor_mounts" output="screen">
    <rosparam file="$(find tag_amcl)/config/robotino_mounts.yaml" command="load"/>
  </node>
  <node if="$(arg tags)" pkg="tag_amcl" type="tag_localizer_node" name="tag_localizer" output="screen"
        required="true">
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
