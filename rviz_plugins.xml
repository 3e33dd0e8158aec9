<!-- rviz plugins of tag_amcl (exported in package.xml as <rviz plugin=.../>). -->
<library path="libtag_amcl_rviz">
  <class name="tag_amcl/LocalizationPanel" type="tag_amcl::LocalizationPanel" base_class_type="rviz::Panel">
    <description>
      State of tag_amcl_node from its ~status (state, particle count, spread, age of the last tag
      seed), with buttons for global localization and re-seeding from AprilTags.
    </description>
  </class>
</library>
