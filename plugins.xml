<!-- tag_amcl's measurement plugins (base class tag_amcl::MeasurementModel,
     include/tag_amcl/ros/measurement_model.h), loaded by tag_amcl_node from
     ~measurement_plugins. -->
<library path="lib/libtag_amcl_plugins">
  <class name="tag_amcl/LandmarkMeasurementModel" type="tag_amcl::LandmarkMeasurementModel"
         base_class_type="tag_amcl::MeasurementModel">
    <description>Siemiatkowska's landmark model: laser lines (Hough + regression), omnicamera vertical
      edges and their intersections with the lines, matched against a feature map built from the
      occupancy map (or loaded); eq. 3 Gaussian-product weights, and a heading hint for the motion
      sampling from the walls' main directions. Subscribes omnicam/image_raw; publishes ~name/status.</description>
  </class>
</library>
