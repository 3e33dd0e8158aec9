#pragma once
// A SimulatorSink that keeps everything, for the simulator's tests.

#include <cstdint>
#include <string>
#include <vector>

#include "tag_amcl/sim/simulator_sink.h"

namespace tag_amcl {
namespace testing {

class SimRecorder : public SimulatorSink {
 public:
  struct Entry {
    char kind;  // o odometry, g ground truth, s scan, c camera, m omnicam
    SimTime stamp;
  };
  void onOdometry(const SimOdometry& o) override {
    odometry.push_back(o);
    order.push_back({'o', o.stamp});
  }
  void onGroundTruth(const SimGroundTruth& g) override {
    truth.push_back(g);
    order.push_back({'g', g.stamp});
  }
  void onScan(const SimScan& s) override {
    scans.push_back(s);
    order.push_back({'s', s.stamp});
  }
  void onCameraImage(const SimImage& i) override {
    camera.push_back({i.stamp, Hash(i.image), i.frame_id});
    order.push_back({'c', i.stamp});
  }
  void onOmniImage(const SimImage& i) override {
    omni.push_back({i.stamp, Hash(i.image), i.frame_id});
    order.push_back({'m', i.stamp});
  }

  struct Frame {
    SimTime stamp;
    uint64_t hash;
    std::string frame_id;
  };
  std::vector<SimOdometry> odometry;
  std::vector<SimGroundTruth> truth;
  std::vector<SimScan> scans;
  std::vector<Frame> camera, omni;
  std::vector<Entry> order;

  // FNV-1a over the pixels.
  static uint64_t Hash(const cv::Mat& image) {
    uint64_t h = 1469598103934665603ULL;
    for (int r = 0; r < image.rows; ++r) {
      const uint8_t* p = image.ptr<uint8_t>(r);
      for (size_t k = 0; k < image.cols * image.elemSize(); ++k) h = (h ^ p[k]) * 1099511628211ULL;
    }
    return h;
  }
};

}  // namespace testing
}  // namespace tag_amcl
