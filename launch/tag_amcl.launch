<!-- tag_amcl_node alone, as a drop-in for amcl:
       roslaunch tag_amcl tag_amcl.launch map_file:=/path/map.yaml [params:=...] [scan:=/scan]
     Needs tf odom -> base_link (the base driver) and base_link -> laser. -->
<launch>
  <arg name="map_file" doc="map_server YAML of the map"/>
  <arg name="params" default="$(find tag_amcl)/config/robotino.yaml" doc="node parameters (amcl names)"/>
  <arg name="scan" default="scan" doc="the laser's LaserScan topic"/>
  <arg name="use_sim_time" default="false" doc="true when playing a bag with --clock"/>
  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="tag_amcl" type="tag_amcl_node" name="tag_amcl" output="screen" required="true">
    <rosparam file="$(arg params)" command="load"/>
    <param name="map_file" value="$(arg map_file)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>
</launch>
