<!-- ThreadSanitizer run (scripts/sanitize.sh thread, via scripts/tsan_run.sh):
     the programs with more than one thread on a short simulated factory bag
     (C920 + omnicamera):
     - tag_localizer_node: libapriltag's worker threads (nthreads 2);
     - tag_amcl_node with the landmark plugin: its omnicamera image callback
       beside the scan callback and timers;
     - localization_panel_probe: the rviz panel's status subscriber on the GUI
       thread and its service-call worker threads (re-seed pressed every 2 s).
     Ends when the bag is played (player is required); record keeps what the
     nodes published, for the script's checks. -->
<launch>
  <arg name="bag"/>
  <arg name="out"/>
  <arg name="rate" default="0.5"/>
  <arg name="probe_seconds" default="20"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock --delay=8 --rate=$(arg rate) $(arg bag)"/>
  <node pkg="rosbag" type="record" name="recorder"
        args="-O $(arg out) /tag_amcl/status /tag_amcl/landmarks/status /tag_seed /amcl_pose"/>
  <node pkg="tag_amcl" type="tag_localizer_node" name="tag_localizer" output="screen">
    <rosparam file="$(find tag_amcl)/config/tag_localizer.yaml" command="load"/>
    <param name="tag_map" value="$(find tag_amcl)/config/tags/factory.yaml"/>
    <remap from="image" to="camera/image_raw"/>
  </node>
  <node pkg="tag_amcl" type="tag_amcl_node" name="tag_amcl" output="screen">
    <rosparam file="$(find tag_amcl)/config/robotino.yaml" command="load"/>
    <rosparam file="$(find tag_amcl)/config/landmarks.yaml" command="load"/>
    <param name="map_file" value="$(find tag_amcl)/maps/factory.yaml"/>
  </node>
  <node pkg="tag_amcl" type="localization_panel_probe" name="panel_probe" output="screen"
        args="--seconds $(arg probe_seconds) --press-every 2"/>
</launch>
