// The simulated camera's timing (issue 12, item 4): a frame is exposed on
// its clock's tick and stamped latency + jitter later, in order and never
// before its exposure; an ideal camera (the default) is unchanged; rolling
// shutter draws each row band's tags from the pose at its own time.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/simulator.h"

namespace tag_amcl {
namespace {

const std::string kScenarios = std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios";

std::string ScenarioText(const std::string& camera_timing, double rate = 30.0) {
  return "name: timing\nseed: 3\nstart_time: 500.0\nduration: 20.0\n"
         "world:\n  map: ../maps/distance_sweep.yaml\n  wall_height: 2.6\n"
         "  tags:\n"
         "    - {id: 0, size: 0.16, position: [0.0, 0.3, 0.45], rpy: [0, 0, 0]}\n"
         "    - {id: 1, size: 0.16, position: [0.0, -0.3, 0.45], rpy: [0, 0, 0]}\n"
         "robot:\n  velocity: {start: [2.0, 0.0, \"180deg\"], commands: [[20.0, 0.0, 0.0, 0.2]]}\n"
         "sensors:\n"
         "  odometry: {model: perfect, rate: 50.0}\n"
         "  camera: {calibration: ../config/cameras/c920_1280x720.yaml, rate: " + std::to_string(rate) +
         ", time_offset: 0.013" + camera_timing + "}\n"
         "  omnicam: {enabled: false}\n";
}

// Records every sample's stream and stamp, and the camera's exposures.
struct TimingRecorder : public SimulatorSink {
  std::vector<SimTime> all_stamps, camera_stamps, camera_exposures;
  bool pixels = false;
  void onOdometry(const SimOdometry& o) override { all_stamps.push_back(o.stamp); }
  void onScan(const SimScan& s) override { all_stamps.push_back(s.stamp); }
  void onGroundTruth(const SimGroundTruth& g) override { all_stamps.push_back(g.stamp); }
  void onCameraImage(const SimImage& i) override {
    all_stamps.push_back(i.stamp);
    camera_stamps.push_back(i.stamp);
    camera_exposures.push_back(i.exposure_stamp);
  }
  void onOmniImage(const SimImage& i) override { all_stamps.push_back(i.stamp); }
  bool wantsCameraPixels() const override { return pixels; }
  bool wantsOmniPixels() const override { return false; }
};

TEST(CameraTimingTest, IdealCameraIsStampedAtItsExposure) {
  Simulator sim(ParseScenario(ScenarioText(""), kScenarios));
  TimingRecorder rec;
  sim.runUntil(sim.endTime(), &rec);
  ASSERT_EQ(rec.camera_stamps.size(), 600u);
  for (size_t k = 0; k < rec.camera_stamps.size(); ++k) {
    EXPECT_EQ(rec.camera_stamps[k], rec.camera_exposures[k]);
    EXPECT_EQ(rec.camera_stamps[k], sim.stampAt(0.013 + k / 30.0)) << k;
  }
}

TEST(CameraTimingTest, StampIsExposurePlusLatencyWithJitterInOrder) {
  Simulator sim(ParseScenario(ScenarioText(", latency: 0.1, latency_jitter: 0.02"), kScenarios));
  TimingRecorder rec;
  sim.runUntil(sim.endTime(), &rec);
  // The last frames arrive after the end: fewer than 600.
  ASSERT_GT(rec.camera_stamps.size(), 590u);
  double sum = 0.0, sum2 = 0.0;
  for (size_t k = 0; k < rec.camera_stamps.size(); ++k) {
    // Exposures on the camera clock's ticks.
    EXPECT_EQ(rec.camera_exposures[k], sim.stampAt(0.013 + k / 30.0)) << k;
    const double latency = SimTimeToSeconds(rec.camera_stamps[k] - rec.camera_exposures[k]);
    EXPECT_GE(latency, 0.0);
    if (k > 0) {
      EXPECT_GT(rec.camera_stamps[k], rec.camera_stamps[k - 1]);
    }
    sum += latency;
    sum2 += latency * latency;
  }
  const double n = rec.camera_stamps.size(), mean = sum / n;
  EXPECT_NEAR(mean, 0.1, 0.003);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.02, 0.003);
  // All streams together still come in stamp order.
  for (size_t k = 1; k < rec.all_stamps.size(); ++k) EXPECT_GE(rec.all_stamps[k], rec.all_stamps[k - 1]);
  // Constant latency without jitter: exactly 0.1 s.
  Simulator fixed(ParseScenario(ScenarioText(", latency: 0.1"), kScenarios));
  TimingRecorder fixed_rec;
  fixed.runUntil(fixed.stampAt(2.0), &fixed_rec);
  ASSERT_FALSE(fixed_rec.camera_stamps.empty());
  for (size_t k = 0; k < fixed_rec.camera_stamps.size(); ++k) {
    EXPECT_EQ(fixed_rec.camera_stamps[k] - fixed_rec.camera_exposures[k], SecondsToSimTime(0.1));
  }
}

TEST(CameraTimingTest, TimingKeysAreValidated) {
  const char* bad[] = {", latency: -0.01", ", latency_jitter: -1", ", rolling_shutter: 0.05",
                       ", rolling_shutter: 0.01, motion_blur: {exposure: 0.01}"};
  const char* field[] = {"sensors.camera.latency", "sensors.camera.latency_jitter", "sensors.camera.rolling_shutter",
                         "cannot be combined"};
  for (int k = 0; k < 4; ++k) {
    try {
      Simulator sim(ParseScenario(ScenarioText(bad[k]), kScenarios));
      ADD_FAILURE() << bad[k] << " was accepted";
    } catch (const std::exception& e) {  // ScenarioError: one line per error, naming the field
      EXPECT_NE(std::string(e.what()).find(field[k]), std::string::npos) << e.what();
    }
  }
}

// Column of the centroid of the dark (tag black) pixels in rows [r0, r1).
double DarkCentroid(const cv::Mat& image, int r0, int r1) {
  double sum = 0.0, count = 0.0;
  for (int v = r0; v < r1; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      if (image.at<uint8_t>(v, u) < 60) {
        sum += u;
        count += 1.0;
      }
    }
  }
  return count > 0 ? sum / count : -1.0;
}

TEST(CameraTimingTest, RollingShutterRowBandsSeeTheTagsAtTheirOwnTime) {
  Simulator sim(ParseScenario(ScenarioText(""), kScenarios));
  CameraRenderer& camera = *sim.cameraRenderer();
  const int h = camera.model().height();
  // Facing the tags (tag centres on the image's centre row), turned a little.
  const Pose2 a(2.0, 0.0, M_PI - 0.03), b(2.0, 0.0, M_PI + 0.03);
  cv::Mat image_a, image_b, same, rolling;
  camera.render(a, nullptr, &image_a);
  camera.render(b, nullptr, &image_b);
  // One pose for every band: the global shutter frame, bit for bit.
  camera.renderRollingShutter(std::vector<Pose2>(180, a), nullptr, &same);
  EXPECT_EQ(cv::norm(same, image_a, cv::NORM_INF), 0.0);
  // The tags straddle the centre row; upper band from a, lower from b.
  camera.renderRollingShutter({a, b}, nullptr, &rolling);
  const int mid = h / 2, tag_top = mid - 60, tag_bottom = mid + 60;
  const double upper = DarkCentroid(rolling, tag_top, mid), lower = DarkCentroid(rolling, mid, tag_bottom);
  ASSERT_GT(upper, 0.0);
  ASSERT_GT(lower, 0.0);
  EXPECT_NEAR(upper, DarkCentroid(image_a, tag_top, mid), 0.5);
  EXPECT_NEAR(lower, DarkCentroid(image_b, mid, tag_bottom), 0.5);
  EXPECT_GT(std::fabs(upper - lower), 20.0);  // 0.06 rad at f ~ 1000 px: ~60 px
}

TEST(CameraTimingTest, SimulatorRendersRollingShutterRowsAtTheirTimes) {
  // Turning at 0.2 rad/s with a 30 ms readout: the first and last rows are
  // 6 mrad apart; the frame equals a rolling-shutter render of the bands'
  // poses, and differs from the global shutter frame at its exposure.
  const Scenario scenario = ParseScenario(ScenarioText(", latency: 0.05, rolling_shutter: 0.03"), kScenarios);
  Simulator sim(scenario);
  struct FrameGrabber : public TimingRecorder {
    cv::Mat first;
    void onCameraImage(const SimImage& i) override {
      TimingRecorder::onCameraImage(i);
      if (first.empty()) first = i.image.clone();
    }
  } rec;
  rec.pixels = true;
  sim.runUntil(sim.stampAt(0.08), &rec);
  ASSERT_EQ(rec.camera_stamps.size(), 1u);
  EXPECT_EQ(rec.camera_stamps[0] - rec.camera_exposures[0], SecondsToSimTime(0.05));
  const double te = sim.timeOf(rec.camera_exposures[0]);
  const int h = sim.cameraRenderer()->model().height();
  const int bands = h / 4;
  std::vector<Pose2> poses;
  for (int k = 0; k < bands; ++k) poses.push_back(sim.motion().truthAt(te + 0.03 * ((k + 0.5) / bands - 0.5)));
  cv::Mat expected, global;
  sim.cameraRenderer()->renderRollingShutter(poses, nullptr, &expected);
  sim.cameraRenderer()->render(sim.motion().truthAt(te), nullptr, &global);
  // Same up to the pixel noise (sigma 2 grey levels).
  cv::Mat diff;
  cv::absdiff(rec.first, expected, diff);
  EXPECT_LT(cv::mean(diff)[0], 2.5);
  EXPECT_GT(cv::norm(expected, global, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
