#pragma once
// Every parameter of tag_localizer_node (private namespace), read in this
// one place. Detector keys are libapriltag's names; solver keys are those of
// tags/tag_solver_params.h.

#include <string>
#include <vector>

#include "tag_amcl/ros/param_reader.h"
#include "tag_amcl/tags/tag_frame_localizer.h"

namespace tag_amcl {

struct TagLocalizerNodeParams {
  std::string tag_map;                      // ~tag_map: tag map YAML (required)
  std::string global_frame_id = "map";      // frame of tag_seed
  std::string base_frame_id = "base_link";  // frame the camera mount is looked up in
  std::string image_transport = "raw";      // raw | compressed (sensor_msgs/CompressedImage on <image>/compressed)
  double tf_timeout = 0.2;                  // s, wait for the camera mount at the image stamp
  bool publish_markers = true;
  // Hz of image time at which frames are decoded while tag_amcl_node tracks
  // and wants no seed (its ~status); every frame otherwise. <= 0: every frame.
  double tracking_detection_rate = 2.0;
  TagFrameLocalizerParams localizer;
};

TagLocalizerNodeParams LoadTagLocalizerNodeParams(ParamReader* reader,
                                                  std::vector<std::string>* errors);

}  // namespace tag_amcl
