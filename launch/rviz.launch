<!-- rviz on tag_amcl: map, particles, amcl_pose and the last tag seed with
     their covariance, the scan, the tags seen, the camera image with the
     detections drawn, tf, and the Localization panel (state, spread, buttons).
       roslaunch tag_amcl rviz.launch [config:=my.rviz]
     Also included by demo.launch with rviz:=true. See docs/rviz.md. -->
<launch>
  <arg name="config" default="$(find tag_amcl)/config/rviz/tag_amcl.rviz" doc="rviz config file"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
</launch>
