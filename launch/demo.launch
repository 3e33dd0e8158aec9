<!-- The whole system on the simulator, no robot needed:
       roslaunch tag_amcl demo.launch [scenario:=factory] [rviz:=true] [rate:=1.0]
     tag_amcl_sim_node plays the Robotino (S300 scan, odometry tf, C920 images
     with real AprilTags) on its own /clock; tag_localizer_node turns tag
     pairs into tag_seed; tag_amcl_node starts UNINITIALIZED and is seeded by
     the first frame that shows two known tags. -->
<launch>
  <arg name="scenario" default="factory" doc="a scenario name: scenarios/NAME.yaml"/>
  <arg name="world" default="$(arg scenario)" doc="its world (maps/WORLD.yaml, config/tags/WORLD.yaml): factory for factory_kidnap"/>
  <arg name="rate" default="1.0" doc="simulated seconds per wall second"/>
  <arg name="rviz" default="false"/>
  <arg name="omnicam" default="false" doc="render the omnicamera too (CPU)"/>
  <arg name="localizer_params" default="$(find tag_amcl)/config/robotino.yaml"/>
  <arg name="tag_params" default="$(find tag_amcl)/config/tag_localizer.yaml"/>
  <arg name="tag_map" default="$(find tag_amcl)/config/tags/$(arg world).yaml"/>
  <arg name="map_file" default="$(find tag_amcl)/maps/$(arg world).yaml"/>

  <param name="use_sim_time" value="true"/>
  <node pkg="tag_amcl" type="tag_amcl_sim_node" name="tag_amcl_sim" output="screen" required="true">
    <param name="scenario" value="$(find tag_amcl)/scenarios/$(arg scenario).yaml"/>
    <param name="rate_factor" value="$(arg rate)"/>
    <param name="omnicam" value="$(arg omnicam)"/>
  </node>
  <node pkg="tag_amcl" type="tag_localizer_node" name="tag_localizer" output="screen" required="true">
    <rosparam file="$(arg tag_params)" command="load"/>
    <param name="tag_map" value="$(arg tag_map)"/>
    <remap from="image" to="camera/image_raw"/>
  </node>
  <node pkg="tag_amcl" type="tag_amcl_node" name="tag_amcl" output="screen" required="true">
    <rosparam file="$(arg localizer_params)" command="load"/>
    <param name="map_file" value="$(arg map_file)"/>
  </node>
  <include if="$(arg rviz)" file="$(find tag_amcl)/launch/rviz.launch"/>
</launch>
