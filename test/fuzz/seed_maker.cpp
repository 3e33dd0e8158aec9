// Writes the seed corpora of the fuzz harnesses into test/fuzz/corpus/<harness>/
// (and the frame test/fuzz/data/tags_640x360.png), from the repository's
// own files and one second of the simulator on scenarios/factory.yaml.
// Run once by hand when a layout changes: build/fuzz/seed_maker <repo>.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "fuzz_support.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/feature_map_io.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/ros/sim_bag_writer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/simulator.h"

namespace fs = std::filesystem;
using namespace tag_amcl;
using fuzz::InputWriter;

namespace {

std::string root;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Put(const std::string& harness, const std::string& name, const std::string& bytes) {
  const std::string dir = root + "/test/fuzz/corpus/" + harness;
  fs::create_directories(dir);
  std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
}

void CopyRepoFile(const std::string& harness, const std::string& relative) {
  Put(harness, fs::path(relative).filename().string(), Slurp(root + "/" + relative));
}

std::string Encode(const cv::Mat& image, const char* ext) {
  std::vector<uchar> out;
  cv::imencode(ext, image, out);
  return std::string(out.begin(), out.end());
}

std::string ScanSeed(const SimScan& s, int mount, bool intensities) {
  InputWriter w;
  for (float v : {s.angle_min, s.angle_max, s.angle_increment, s.time_increment, s.scan_time, s.range_min,
                  s.range_max}) {
    w.put<float>(v);
  }
  w.put<uint8_t>(static_cast<uint8_t>(mount));
  w.put<uint32_t>(static_cast<uint32_t>(s.ranges.size()));
  for (float r : s.ranges) w.put<float>(r);
  if (intensities) {
    for (size_t k = 0; k < s.ranges.size(); ++k) w.put<float>(100.0f);
  }
  return w.data();
}

std::string CameraInfoSeed(const CameraCalibration& c, bool process) {
  InputWriter w;
  w.put<uint32_t>(c.width);
  w.put<uint32_t>(c.height);
  w.string(c.distortion_model);
  w.put<uint8_t>(static_cast<uint8_t>(c.D.size()));
  for (double d : c.D) w.put<double>(d);
  for (int r = 0; r < 3; ++r) for (int q = 0; q < 3; ++q) w.put<double>(c.K(r, q));
  for (int r = 0; r < 3; ++r) for (int q = 0; q < 3; ++q) w.put<double>(c.R(r, q));
  for (int r = 0; r < 3; ++r) for (int q = 0; q < 4; ++q) w.put<double>(c.P(r, q));
  w.put<uint8_t>(process ? 1 : 0);
  return w.data();
}

std::string ImageSeed(const cv::Mat& bgr_or_gray, const std::string& encoding) {
  InputWriter w;
  w.put<uint32_t>(bgr_or_gray.cols);
  w.put<uint32_t>(bgr_or_gray.rows);
  w.put<uint32_t>(static_cast<uint32_t>(bgr_or_gray.step[0]));
  w.put<uint8_t>(0);
  w.string(encoding);
  w.put<uint32_t>(0);
  w.put<uint32_t>(0);
  w.bytes(bgr_or_gray.data, bgr_or_gray.step[0] * bgr_or_gray.rows);
  return w.data();
}

std::string CompressedSeed(const std::string& format, const std::string& bytes, const cv::Mat& image) {
  InputWriter w;
  w.string(format);
  w.put<uint32_t>(image.cols);
  w.put<uint32_t>(image.rows);
  w.bytes(bytes.data(), bytes.size());
  return w.data();
}

// Forwards everything but the camera images (they would make the bag large).
class NoImages : public SimulatorSink {
 public:
  explicit NoImages(SimulatorSink* next) : next_(next) {}
  void onOdometry(const SimOdometry& o) override { next_->onOdometry(o); }
  void onGroundTruth(const SimGroundTruth& g) override { next_->onGroundTruth(g); }
  void onScan(const SimScan& s) override { next_->onScan(s); }
  bool wantsCameraPixels() const override { return false; }
  bool wantsOmniPixels() const override { return false; }

 private:
  SimulatorSink* next_;
};

class Capture : public SimulatorSink {
 public:
  std::vector<SimScan> scans;
  std::vector<cv::Mat> frames;
  void onScan(const SimScan& s) override { scans.push_back(s); }
  void onCameraImage(const SimImage& i) override { frames.push_back(i.image.clone()); }
  bool wantsOmniPixels() const override { return false; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: seed_maker REPO\n";
    return 2;
  }
  root = argv[1];

  // --- files, as they are in the repository
  for (const char* f : {"config/tags/factory.yaml", "config/tags/trap.yaml", "test/ros/fixtures/factory_tag1_moved.yaml"}) {
    CopyRepoFile("fuzz_tag_map", f);
  }
  for (const char* f : {"scenarios/factory_kidnap.yaml", "scenarios/trap.yaml", "scenarios/corridor.yaml",
                        "scenarios/factory_clutter_kidnap_blind.yaml", "scenarios/factory_latency.yaml",
                        "scenarios/factory_odometry_bias.yaml"}) {
    CopyRepoFile("fuzz_scenario", f);
  }
  for (const char* f : {"config/cameras/c920_1280x720.yaml", "config/cameras/c920_1920x1080.yaml",
                        "config/cameras/omnicam.yaml"}) {
    CopyRepoFile("fuzz_camera_calibration", f);
  }
  CopyRepoFile("fuzz_offline_params", "config/robotino.yaml");
  Put("fuzz_offline_params", "minimal.yaml",
      "map_file: map.yaml\ninitial_pose_x: 0.5\ninitial_pose_y: 0.5\ninitial_pose_a: 0.0\n"
      "odom_model_type: omni-corrected\nlaser_model_type: likelihood_field_prob\nmax_particles: 300\n");

  // --- maps: a crop of the trap map as PGM / PNG (gray, RGBA), the modes
  {
    const cv::Mat trap = cv::imread(root + "/maps/trap.pgm", cv::IMREAD_GRAYSCALE);
    const cv::Mat crop = trap(cv::Rect(80, 60, 60, 45)).clone();
    const std::string yaml = "image: image\nresolution: 0.05\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    const std::string split = "\n#FUZZ-SPLIT#\n";
    Put("fuzz_map_yaml", "trap_crop_pgm", yaml + split + Encode(crop, ".pgm"));
    Put("fuzz_map_yaml", "trap_crop_png", yaml + "mode: scale\n" + split + Encode(crop, ".png"));
    cv::Mat rgba;
    cv::cvtColor(crop, rgba, cv::COLOR_GRAY2BGRA);
    Put("fuzz_map_yaml", "trap_crop_rgba_png",
        "image: image\nresolution: 0.1\norigin: [0, 0, 0.3]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: raw\n" + split + Encode(rgba, ".png"));
  }

  // --- feature map: built from the trap crop
  {
    const OccupancyMap map = LoadMapFromYaml(root + "/maps/trap.yaml");
    const FeatureMap features = BuildFeatureMap(map, FeatureMapBuildParams{}, {{1.0, 1.0}, {2.0, -1.0}});
    const std::string path = fuzz::ScratchDir() + "/features.yaml";
    SaveFeatureMap(features, path);
    Put("fuzz_feature_map", "trap_features.yaml", Slurp(path));
  }

  // --- one second of the factory: scans, a 640x360 frame, a bag
  Scenario scenario = LoadScenario(root + "/scenarios/factory.yaml");
  scenario.omnicam.enabled = false;
  CameraCalibration& c = scenario.camera.calibration;
  c.width /= 2;
  c.height /= 2;
  c.K.topRows(2) *= 0.5;
  c.P.topRows(2) *= 0.5;
  scenario.duration = 1.0;
  {
    Simulator simulator(scenario);
    Capture capture;
    simulator.runUntil(simulator.stampAt(1.0), &capture);
    if (capture.scans.empty() || capture.frames.empty()) throw std::runtime_error("no scan or frame");
    const SimScan& s = capture.scans.front();
    Put("fuzz_laser_scan", "s300", ScanSeed(s, 0, false));
    Put("fuzz_laser_scan", "s300_intensities_upside_down", ScanSeed(s, 1, true));
    SimScan reversed = s;  // a clockwise laser
    std::swap(reversed.angle_min, reversed.angle_max);
    reversed.angle_increment = -reversed.angle_increment;
    Put("fuzz_laser_scan", "s300_clockwise_turned", ScanSeed(reversed, 2, false));

    cv::Mat gray = capture.frames.back();
    if (gray.channels() == 3) cv::cvtColor(gray, gray, cv::COLOR_BGR2GRAY);
    fs::create_directories(root + "/test/fuzz/data");
    cv::imwrite(root + "/test/fuzz/data/tags_640x360.png", gray);
    Put("fuzz_camera_info", "factory_640x360", CameraInfoSeed(c, true));
    CameraCalibration full = LoadCameraCalibration(root + "/config/cameras/c920_1280x720.yaml");
    Put("fuzz_camera_info", "c920_1280x720", CameraInfoSeed(full, false));

    cv::Mat small;
    cv::resize(gray, small, cv::Size(160, 90), 0, 0, cv::INTER_AREA);
    const cv::Mat tags = gray(cv::Rect(160, 60, 320, 240)).clone();
    Put("fuzz_image", "mono8_320x240", ImageSeed(tags, "mono8"));
    cv::Mat bgr;
    cv::cvtColor(small, bgr, cv::COLOR_GRAY2BGR);
    Put("fuzz_image", "bgr8_160x90", ImageSeed(bgr, "bgr8"));
    cv::Mat rgba;
    cv::cvtColor(small, rgba, cv::COLOR_GRAY2RGBA);
    Put("fuzz_image", "rgba8_160x90", ImageSeed(rgba, "rgba8"));
    cv::Mat mono16;
    small.convertTo(mono16, CV_16U, 256.0);
    Put("fuzz_image", "mono16_160x90", ImageSeed(mono16, "mono16"));
    Put("fuzz_compressed_image", "jpeg_320x240", CompressedSeed("mono8; jpeg compressed ", Encode(tags, ".jpg"), tags));
    Put("fuzz_compressed_image", "png_160x90", CompressedSeed("bgr8; png compressed bgr8", Encode(bgr, ".png"), bgr));
  }
  for (const char* compression : {"none", "lz4", "bz2"}) {
    Simulator simulator(scenario);
    const std::string path = fuzz::ScratchDir() + "/seed.bag";
    SimBagOptions options;
    options.compression = compression;
    options.write_ground_truth = false;
    {
      SimBagWriter writer(path, simulator, options);
      NoImages sink(&writer);
      simulator.runUntil(simulator.stampAt(0.35), &sink);
      writer.close();
    }
    Put("fuzz_bag", std::string("factory_") + compression + ".bag", Slurp(path));
  }
  std::cout << "seeds written under " << root << "/test/fuzz/corpus\n";
  return 0;
}
