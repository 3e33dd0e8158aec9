// tag_amcl_tag_noise_fit: measures the error of detected tag centres in
// base_link against the truth on rendered C920 frames, over range and
// incidence, for fitting TagSolverParams' position noise model (issue 4,
// item 3). The world, camera, mount and image noise are a scenario's
// (scenarios/distance_sweep.yaml); its tags are replaced by two tags on
// stands 0.15 m in front of the wall at y = +-0.3 m, turned by +theta and
// -theta about the vertical, so that both are seen at incidence ~theta. For
// every range, theta and repetition the robot stands at that range from the
// tags facing them, jittered (position, heading) so that every repetition
// samples a new sub-pixel phase, the frame is rendered with fresh pixel
// noise and the real pipeline runs on it (AprilTagDetector,
// TagPoseEstimator, ObserveTagInBase). One CSV row per tag and frame;
// tools/fit_tag_noise.py fits the model to it.
//
// With --rotation-series DIR (../shared/data/apriltag/rotation_series) it
// also writes the real photos' tag poses (centre, rotation, incidence) and
// refined corners, for the tool's check of the model against real images
// and for tools/rotation_series_rig_fit.py; without --scenario and --output
// it writes only those.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/command_line.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/camera_renderer.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/world.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "tag_amcl/tags/tag_pose_estimator.h"

#include <yaml-cpp/yaml.h>

#include <opencv2/imgcodecs.hpp>

namespace {

using tag_amcl::Pose2;

void Usage() {
  std::cerr << "usage: tag_amcl_tag_noise_fit --scenario SCENARIO.yaml --output SAMPLES.csv\n"
               "         [--ranges R1,R2,...] [--incidences-deg A1,A2,...] [--repetitions N]\n"
               "         [--seed N] [--quad-decimate F] [--quad-sigma S] [--tag-size M]\n"
               "         [--rotation-series DIR --rotation-output POSES.csv]\n"
               "       tag_amcl_tag_noise_fit --rotation-series DIR --rotation-output POSES.csv\n"
               "Defaults: ranges 1..5 m in 0.5 m steps, incidences 0..60 deg in 10 deg steps,\n"
               "10 repetitions, seed 1, the detector's defaults (AprilTagDetectorParams), tag 0.16 m.\n";
}

// The rotation series' tag pose in every image (rectified: no distortion).
void WriteRotationSeries(const std::string& dir, const std::string& output) {
  const YAML::Node info = YAML::LoadFile(dir + "/test_info.yaml");
  tag_amcl::CameraCalibration calibration;
  calibration.width = info["width"].as<int>();
  calibration.height = info["height"].as<int>();
  calibration.distortion_model = "none";
  const std::vector<double> k = info["K"].as<std::vector<double>>();
  for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) calibration.K(r, c) = k.at(r * 3 + c);
  const double tag_size = info["tag_size"].as<double>();
  tag_amcl::AprilTagDetectorParams params;
  params.quad_decimate = 1.0;
  tag_amcl::AprilTagDetector detector(params);
  detector.setCalibration(calibration);
  const tag_amcl::TagPoseEstimator estimator(calibration);
  std::ofstream csv(output);
  if (!csv) throw std::runtime_error("cannot write " + output);
  csv << "angle_deg,x,y,z,r0,r1,r2,r3,r4,r5,r6,r7,r8,incidence_deg,reprojection_px,fx,tag_size,"
         "u0,v0,u1,v1,u2,v2,u3,v3\n";
  for (const YAML::Node& file : info["files"]) {
    const std::string name = file.as<std::string>();
    const cv::Mat gray = cv::imread(dir + "/" + name, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw std::runtime_error("cannot read " + dir + "/" + name);
    const std::vector<tag_amcl::TagDetection> detections = detector.detect(gray);
    if (detections.size() != 1) throw std::runtime_error(name + ": expected one tag");
    Eigen::Isometry3d t;
    double reprojection = 0.0;
    std::string why;
    if (!estimator.estimate(detections[0], tag_size, &t, &reprojection, &why)) throw std::runtime_error(name + ": " + why);
    const std::string stem = name.substr(name.rfind('_') + 1);
    const double incidence = tag_amcl::ObserveTagInBase(detections[0], t, Eigen::Isometry3d::Identity()).incidence;
    csv << std::stoi(stem.substr(0, stem.find('.')));
    char buf[64];
    for (int i = 0; i < 3; ++i) {
      std::snprintf(buf, sizeof(buf), ",%.7f", t.translation()[i]);
      csv << buf;
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        std::snprintf(buf, sizeof(buf), ",%.9f", t.linear()(r, c));
        csv << buf;
      }
    }
    std::snprintf(buf, sizeof(buf), ",%.3f,%.4f,%.6f,%.4f", incidence * 180.0 / M_PI, reprojection,
                  calibration.K(0, 0), tag_size);
    csv << buf;
    for (const Eigen::Vector2d& c : detections[0].corners) {  // refined, libapriltag's order
      std::snprintf(buf, sizeof(buf), ",%.4f,%.4f", c.x(), c.y());
      csv << buf;
    }
    csv << "\n";
  }
  std::printf("rotation series: %zu images, poses in %s\n", info["files"].size(), output.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, output, rotation_dir, rotation_output;
  std::vector<double> ranges = {1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0};
  std::vector<double> incidences_deg = {0, 10, 20, 30, 40, 50, 60};
  int repetitions = 10;
  unsigned long long seed = 1;
  double quad_decimate = tag_amcl::AprilTagDetectorParams().quad_decimate;
  double quad_sigma = tag_amcl::AprilTagDetectorParams().quad_sigma;
  double tag_size = 0.16;
  auto option = [&](tag_amcl::CommandLine& args) {
    if (args.is("--scenario")) scenario_path = args.value();
    else if (args.is("--output")) output = args.value();
    else if (args.is("--ranges")) ranges = tag_amcl::ParseLooseNumberList(args.value());
    else if (args.is("--incidences-deg")) incidences_deg = tag_amcl::ParseLooseNumberList(args.value());
    else if (args.is("--repetitions")) repetitions = std::atoi(args.value().c_str());
    else if (args.is("--seed")) seed = std::strtoull(args.value().c_str(), nullptr, 10);
    else if (args.is("--quad-decimate")) quad_decimate = std::atof(args.value().c_str());
    else if (args.is("--quad-sigma")) quad_sigma = std::atof(args.value().c_str());
    else if (args.is("--tag-size")) tag_size = std::atof(args.value().c_str());
    else if (args.is("--rotation-series")) rotation_dir = args.value();
    else if (args.is("--rotation-output")) rotation_output = args.value();
    else return false;
    return true;
  };
  const std::optional<int> status =
      tag_amcl::ReadCommandLine(argc, argv, "tag_amcl_tag_noise_fit", Usage, option, "unknown argument");
  if (status) return *status;
  const bool rotation_only = scenario_path.empty() && output.empty() && !rotation_dir.empty();
  if (rotation_only && !rotation_output.empty()) {
    try {
      WriteRotationSeries(rotation_dir, rotation_output);
    } catch (const std::exception& e) {
      std::cerr << "tag_amcl_tag_noise_fit: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  if (scenario_path.empty() || output.empty() || repetitions < 1 || ranges.empty() || incidences_deg.empty() ||
      rotation_dir.empty() != rotation_output.empty()) {
    Usage();
    return 2;
  }
  try {
    if (!rotation_dir.empty()) WriteRotationSeries(rotation_dir, rotation_output);
    const tag_amcl::Scenario scenario = tag_amcl::LoadScenario(scenario_path);
    if (!scenario.camera.enabled) throw std::runtime_error(scenario_path + ": the scenario has no camera");
    const Eigen::Isometry3d optical_in_base =
        scenario.camera.camera_in_base.toIsometry() * tag_amcl::OpticalFrameInBodyFrame();
    const tag_amcl::OccupancyMap map = tag_amcl::LoadMapFromYaml(scenario.world.map_yaml);

    tag_amcl::AprilTagDetectorParams detector_params;
    detector_params.quad_decimate = quad_decimate;
    detector_params.quad_sigma = quad_sigma;
    tag_amcl::AprilTagDetector detector(detector_params);
    detector.setCalibration(scenario.camera.calibration);
    const tag_amcl::TagPoseEstimator estimator(scenario.camera.calibration);
    tag_amcl::Rng rng(seed);

    std::ofstream csv(output);
    if (!csv) throw std::runtime_error("cannot write " + output);
    csv << "range_set,incidence_set_deg,repetition,id,range,incidence_deg,detected,err_x,err_y,err_z,"
           "err_along,err_across,normal_yaw_err_deg,reprojection_px,decision_margin\n";
    const double tag_x = 0.15, tag_y = 0.3, tag_z = scenario.camera.camera_in_base.z;
    int frames = 0, missed = 0;
    for (double theta_deg : incidences_deg) {
      for (double range : ranges) {
        // World with the two tags (the walls and light of the scenario), each
        // turned to face the camera's nominal place and then theta away from
        // it, so that it is seen at incidence ~theta.
        tag_amcl::WorldParams world_params = scenario.world;
        world_params.tags.clear();
        world_params.stations.clear();
        for (int id = 0; id < 2; ++id) {
          tag_amcl::WorldTagParams t;
          t.id = id;
          t.size = tag_size;
          const double side = id == 0 ? 1.0 : -1.0;
          const double facing_camera = -side * std::atan2(tag_y, range);
          t.pose_in_map = tag_amcl::Pose3{tag_x, side * tag_y, tag_z, 0.0, 0.0,
                                          facing_camera + side * theta_deg * M_PI / 180.0};
          world_params.tags.push_back(t);
        }
        const tag_amcl::World world(world_params, map);
        tag_amcl::CameraRenderer renderer(scenario.camera.render, scenario.camera.calibration, optical_in_base,
                                          world);
        for (int rep = 0; rep < repetitions; ++rep) {
          // Camera `range` from the tags' line, jittered 5 cm and 2 deg.
          const Pose2 base(tag_x + range - optical_in_base.translation().x() + rng.uniform(-0.05, 0.05),
                           rng.uniform(-0.05, 0.05), M_PI + rng.uniform(-2.0, 2.0) * M_PI / 180.0);
          cv::Mat image;
          renderer.render(base, &rng, &image);
          ++frames;
          const std::vector<tag_amcl::TagDetection> detections = detector.detect(image);
          for (int index = 0; index < 2; ++index) {
            const tag_amcl::WorldTag& tag = world.tags()[index];
            const Eigen::Isometry3d truth_in_base = tag_amcl::ToIsometry3(base).inverse() * tag.tag_in_map;
            const Eigen::Vector3d camera_in_base = optical_in_base.translation();
            const Eigen::Vector3d to_camera = (camera_in_base - truth_in_base.translation()).normalized();
            const double true_incidence = std::acos(std::min(1.0, truth_in_base.linear().col(2).dot(to_camera)));
            const double true_range = truth_in_base.translation().head<2>().norm();
            const tag_amcl::TagDetection* found = nullptr;
            for (const auto& d : detections) {
              if (d.id == tag.id) found = &d;
            }
            Eigen::Isometry3d tag_in_camera;
            double reprojection = 0.0;
            std::string why;
            const bool ok = found && estimator.estimate(*found, tag_size, &tag_in_camera, &reprojection, &why);
            char row[512];
            if (!ok) {
              ++missed;
              std::snprintf(row, sizeof(row), "%.2f,%.0f,%d,%d,%.4f,%.2f,0,,,,,,,,\n", range, theta_deg, rep, tag.id,
                            true_range, true_incidence * 180.0 / M_PI);
              csv << row;
              continue;
            }
            const tag_amcl::TagObservation o = tag_amcl::ObserveTagInBase(*found, tag_in_camera, optical_in_base);
            const Eigen::Vector3d error = o.center_in_base - truth_in_base.translation();
            // Floor-plane error along and across the line of sight.
            const Eigen::Vector2d sight = (truth_in_base.translation() - camera_in_base).head<2>().normalized();
            const double along = error.head<2>().dot(sight);
            const double across = sight.x() * error.y() - sight.y() * error.x();
            const Eigen::Vector3d n = truth_in_base.linear().col(2);
            const double yaw_error = tag_amcl::NormalizeAngle(o.normal_yaw_in_base - std::atan2(n.y(), n.x()));
            std::snprintf(row, sizeof(row), "%.2f,%.0f,%d,%d,%.4f,%.2f,1,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.3f,%.1f\n",
                          range, theta_deg, rep, tag.id, true_range, true_incidence * 180.0 / M_PI, error.x(),
                          error.y(), error.z(), along, across, yaw_error * 180.0 / M_PI, reprojection,
                          found->decision_margin);
            csv << row;
          }
        }
      }
      std::fprintf(stderr, "incidence %.0f deg done (%d frames, %d tags missed so far)\n", theta_deg, frames, missed);
    }
    std::printf("%d frames, %d tag views missed, samples in %s\n", frames, missed, output.c_str());
  } catch (const std::exception& e) {
    std::cerr << "tag_amcl_tag_noise_fit: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
