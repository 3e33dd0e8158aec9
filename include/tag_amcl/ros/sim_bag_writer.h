#pragma once
// Writes a simulated run into a rosbag, the topics a real Robotino recording
// has (/scan, /odom, /tf, /tf_static latched, /camera/image_raw,
// /camera/camera_info, /omnicam/image_raw) plus /ground_truth. No ROS master
// needed; nothing in the bag depends on the wall clock, so the same scenario
// and seed give a byte-identical file.

#include <rosbag/bag.h>

#include <map>
#include <string>

#include "tag_amcl/sim/simulator.h"
#include "tag_amcl/sim/simulator_sink.h"

namespace tag_amcl {

struct SimBagOptions {
  std::string compression = "none";  // none | lz4 | bz2
  bool write_ground_truth = true;
};

class SimBagWriter : public SimulatorSink {
 public:
  // Opens `path` for writing and writes the static transforms at the run's
  // start. Throws std::runtime_error naming the file.
  SimBagWriter(const std::string& path, const Simulator& simulator, const SimBagOptions& options);
  ~SimBagWriter() override;

  void onOdometry(const SimOdometry& odometry) override;
  void onGroundTruth(const SimGroundTruth& truth) override;
  void onScan(const SimScan& scan) override;
  void onCameraImage(const SimImage& image) override;
  void onOmniImage(const SimImage& image) override;

  void close();
  // Messages written per topic.
  const std::map<std::string, int>& counts() const { return counts_; }

 private:
  template <typename M>
  void write(const std::string& topic, SimTime stamp, const M& msg);

  rosbag::Bag bag_;
  const SimBagOptions options_;
  const CameraCalibration* camera_calibration_ = nullptr;
  std::string camera_optical_frame_;
  std::map<std::string, int> counts_;
};

}  // namespace tag_amcl
