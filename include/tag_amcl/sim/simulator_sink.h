#pragma once
// Receives the simulator's samples in stamp order (odometry before the other
// sensors when stamps tie, so a consumer always has the odometry of a
// scan's stamp). The live node publishes them, the bag writer writes them,
// tests collect them. Every method has an empty default.

#include "tag_amcl/sim/sim_outputs.h"

namespace tag_amcl {

class SimulatorSink {
 public:
  virtual ~SimulatorSink() = default;
  virtual void onOdometry(const SimOdometry& /*odometry*/) {}
  virtual void onGroundTruth(const SimGroundTruth& /*truth*/) {}
  virtual void onScan(const SimScan& /*scan*/) {}
  virtual void onCameraImage(const SimImage& /*image*/) {}
  virtual void onOmniImage(const SimImage& /*image*/) {}
  // False: nobody needs this frame's pixels (the live node without
  // subscribers); the simulator then skips rendering and passes an image
  // with an empty cv::Mat, so camera_info still goes out. Every frame's
  // noise depends only on (seed, stamp), so skipped frames change nothing.
  virtual bool wantsCameraPixels() const { return true; }
  virtual bool wantsOmniPixels() const { return true; }
};

}  // namespace tag_amcl
