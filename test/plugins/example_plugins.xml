<!-- The example measurement plugin of the tests (test/plugins/). A plugin
     from another package is declared the same way in that package. -->
<library path="lib/libtag_amcl_example_plugin">
  <class name="tag_amcl_test/ExampleMeasurementModel" type="tag_amcl_test::ExampleMeasurementModel"
         base_class_type="tag_amcl::MeasurementModel">
    <description>Favours particles near (~x, ~y) with a Gaussian of ~sigma; publishes ~calls.</description>
  </class>
</library>
