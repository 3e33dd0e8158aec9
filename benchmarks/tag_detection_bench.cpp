// tag_detection_bench: time of the tag front end on one camera frame:
// AprilTagDetector::detect + TagPoseEstimator::estimate + ObserveTagInBase
// for every detection (what tag_localizer_node does per image before the
// solver), on rendered C920 frames of the distance_sweep world with its two
// 0.16 m tags 2 m ahead, at 1280x720 and 1920x1080, for several
// quad_decimate values and thread counts, with and without the pattern
// alignment of the corners (refine_corners). Prints median and p95 over the
// repetitions and the machine it ran on (DESIGN.md: benchmarks print
// figures, not verdicts of a test; exits 0 either way). Goal (issue 4):
// 1280x720 with two tags, 2 threads, median <= 15 ms.
//
// Usage (from the repository root):
//   tag_detection_bench [--scenario scenarios/distance_sweep.yaml]
//                       [--calibration-1080 config/cameras/c920_1920x1080.yaml]
//                       [--reps N] [--decimates 1,1.5,2,3] [--threads 1,2] [--sigmas 0,0.8]
//                       [--refine 0,1] [--range M] [--profile DECIMATE:THREADS:HEIGHT[:SIGMA[:REFINE]]]
//                       [--write-frames DIR]
// --profile loops forever on one configuration (for perf); --write-frames
// saves the two rendered frames as PNG.
//
// No ROS: only the core library (tag_amcl_core).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "bench_support.h"
#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/common/command_line.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/camera_renderer.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/tags/tag_family.h"
#include "tag_amcl/sim/world.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "tag_amcl/tags/tag_pose_estimator.h"

namespace tag_amcl {
namespace bench {
namespace {

struct Frame {
  std::string name;
  cv::Mat image;
  CameraCalibration calibration;
};

// The scenario's world and camera mount, base_link at (base_x, 0) facing the
// tag wall (-x), rendered at the given calibration with the scenario's image
// noise.
Frame RenderFrame(const Scenario& scenario, const World& world, const CameraCalibration& calibration, double base_x) {
  const Eigen::Isometry3d optical_in_base = scenario.camera.camera_in_base.toIsometry() * OpticalFrameInBodyFrame();
  CameraRenderer renderer(scenario.camera.render, calibration, optical_in_base, world);
  Rng rng(1);
  Frame f;
  f.name = std::to_string(calibration.width) + "x" + std::to_string(calibration.height);
  f.calibration = calibration;
  renderer.render(Pose2(base_x, 0.0, M_PI), &rng, &f.image);
  return f;
}

struct Timing {
  Stats total, detect, estimate;
  size_t detections = 0;
};

Timing Run(const Frame& frame, const Eigen::Isometry3d& optical_in_base, double decimate, double sigma, int threads,
           bool refine, int reps, double tag_size) {
  AprilTagDetectorParams params;
  params.refine_corners = refine;
  params.quad_decimate = decimate;
  params.quad_sigma = sigma;
  params.nthreads = threads;
  AprilTagDetector detector(params);
  detector.setCalibration(frame.calibration);
  const TagPoseEstimator estimator(frame.calibration);
  std::vector<double> total, detect, estimate;
  Timing t;
  for (int rep = -3; rep < reps; ++rep) {  // 3 warm-up runs
    const Clock::time_point t0 = Clock::now();
    const std::vector<TagDetection> detections = detector.detect(frame.image);
    const Clock::time_point t1 = Clock::now();
    double checksum = 0.0;
    for (const TagDetection& d : detections) {
      Eigen::Isometry3d tag_in_camera;
      if (estimator.estimate(d, tag_size, &tag_in_camera, nullptr, nullptr)) {
        checksum += ObserveTagInBase(d, tag_in_camera, optical_in_base).position_in_base.x();
      }
    }
    const Clock::time_point t2 = Clock::now();
    asm volatile("" : : "r,m"(checksum) : "memory");
    t.detections = detections.size();
    if (rep < 0) continue;
    total.push_back(MsSince(t0, t2));
    detect.push_back(MsSince(t0, t1));
    estimate.push_back(MsSince(t1, t2));
  }
  t.total = Summarize(total);
  t.detect = Summarize(detect);
  t.estimate = Summarize(estimate);
  return t;
}

// The corner refinement alone (TagCornerRefiner::refine on libapriltag's
// corners of the frame's tags, template cache warm), per tag, with the
// frame's lens model and as if the image were undistorted.
void TimeRefinement(const Frame& frame, int reps) {
  AprilTagDetectorParams params;
  params.refine_corners = false;
  const std::vector<TagDetection> detections = AprilTagDetector(params).detect(frame.image);
  if (detections.empty()) return;
  const TagFamily family(detections[0].family);
  // Patterns drawn once, as the detector caches them per id.
  std::vector<TagPattern> patterns;
  for (const TagDetection& d : detections) patterns.push_back(family.pattern(d.id));
  TagCornerRefiner refiner{TagCornerRefinerParams{}};
  const LensDistortion lens(frame.calibration);
  for (const LensDistortion* model : {&lens, static_cast<const LensDistortion*>(nullptr)}) {
    int refined = 0;
    const Stats s = TimeIt(reps, 3, [&] {
      refined = 0;
      for (size_t k = 0; k < detections.size(); ++k) {
        auto corners = detections[k].corners;
        refined += refiner.refine(frame.image, patterns[k], model, &corners) ? 1 : 0;
      }
    });
    std::printf("%-10s corner refinement, %s: %d of %zu tags refined, %.3f / %.3f ms per tag (median / p95)\n",
                frame.name.c_str(), model ? "through the lens model" : "no lens model", refined, detections.size(),
                s.median / detections.size(), s.p95 / detections.size());
  }
}

int Main(int argc, char** argv) {
  std::string scenario_path = "scenarios/distance_sweep.yaml";
  std::string calibration_1080 = "config/cameras/c920_1920x1080.yaml";
  std::vector<double> decimates = {1.0, 1.5, 2.0, 3.0};
  std::vector<double> threads = {1, 2};
  std::vector<double> sigmas = {0.0, 0.8};
  std::vector<double> refines = {0, 1};
  int reps = 100;
  double range = 2.0;
  std::string profile, frames_dir;
  CommandLine args(argc, argv);
  try {
    while (args.next()) {
      if (args.is("--scenario")) scenario_path = args.value();
      else if (args.is("--calibration-1080")) calibration_1080 = args.value();
      else if (args.is("--reps")) reps = std::max(1, std::atoi(args.value().c_str()));
      else if (args.is("--decimates")) decimates = ParseLooseNumberList(args.value());
      else if (args.is("--threads")) threads = ParseLooseNumberList(args.value());
      else if (args.is("--sigmas")) sigmas = ParseLooseNumberList(args.value());
      else if (args.is("--refine")) refines = ParseLooseNumberList(args.value());
      else if (args.is("--range")) range = std::atof(args.value().c_str());
      else if (args.is("--profile")) profile = args.value();
      else if (args.is("--write-frames")) frames_dir = args.value();
      else {
        std::fprintf(stderr, "tag_detection_bench: unknown argument %s (see the file's header)\n",
                     args.option().c_str());
        return 2;
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tag_detection_bench: %s\n", e.what());
    return 2;
  }
  const Scenario scenario = LoadScenario(scenario_path);
  const World world(scenario.world, LoadMapFromYaml(scenario.world.map_yaml));
  const double tag_size = world.tags().empty() ? 0.16 : world.tags().front().size;
  const Eigen::Isometry3d optical_in_base = scenario.camera.camera_in_base.toIsometry() * OpticalFrameInBodyFrame();
  // Robot pose: camera `range` from the wall.
  const double base_x = range - scenario.camera.camera_in_base.x;
  std::vector<Frame> frames = {RenderFrame(scenario, world, scenario.camera.calibration, base_x),
                               RenderFrame(scenario, world, LoadCameraCalibration(calibration_1080), base_x)};

  for (const Frame& frame : frames) {
    if (frames_dir.empty()) break;
    const std::string path = frames_dir + "/tag_detection_bench_" + frame.name + ".png";
    if (!cv::imwrite(path, frame.image)) throw std::runtime_error("cannot write " + path);
    std::printf("frame written: %s\n", path.c_str());
  }

  if (!profile.empty()) {
    const std::vector<double> p = ParseLooseNumberList(profile);
    const Frame& frame = p.size() > 2 && p[2] > 800 ? frames[1] : frames[0];
    const double sigma = p.size() > 3 ? p[3] : 0.0;
    std::fprintf(stderr, "profiling %s, quad_decimate %.2f, %d threads, quad_sigma %.2f: Ctrl-C to stop\n",
                 frame.name.c_str(), p[0], static_cast<int>(p[1]), sigma);
    const bool refine = p.size() > 4 && p[4] != 0.0;
    for (;;) Run(frame, optical_in_base, p[0], sigma, static_cast<int>(p[1]), refine, 1000, tag_size);
  }

  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  std::printf("tag_detection_bench: %s, %ld online CPUs (%s), load average %s\n", CpuModel().c_str(),
              sysconf(_SC_NPROCESSORS_ONLN), host, LoadAverage().c_str());
  std::printf("frames: %s world, %zu tags of %.2f m, camera %.1f m from them, %d repetitions (+3 warm-up)\n",
              scenario.name.c_str(), world.tags().size(), tag_size, range, reps);
  std::printf("%-10s %8s %6s %7s %6s %5s | %-15s | %-15s | %-15s\n", "frame", "decimate", "sigma", "threads",
              "refine", "tags", "total med/p95", "detect med/p95", "pose med/p95");
  for (const Frame& frame : frames) {
    for (double sigma : sigmas) {
      for (double decimate : decimates) {
        for (double th : threads) {
          for (double refine : refines) {
            const Timing t =
                Run(frame, optical_in_base, decimate, sigma, static_cast<int>(th), refine != 0.0, reps, tag_size);
            std::printf("%-10s %8.2f %6.2f %7d %6s %5zu | %6.2f / %6.2f | %6.2f / %6.2f | %6.3f / %6.3f  ms\n",
                        frame.name.c_str(), decimate, sigma, static_cast<int>(th), refine != 0.0 ? "yes" : "no",
                        t.detections, t.total.median, t.total.p95, t.detect.median, t.detect.p95, t.estimate.median,
                        t.estimate.p95);
            const AprilTagDetectorParams defaults;
            if (frame.calibration.height == 720 && static_cast<int>(th) == 2 && decimate == defaults.quad_decimate &&
                sigma == defaults.quad_sigma && (refine != 0.0) == defaults.refine_corners) {
              std::printf("  goal (1280x720, two tags, 2 threads, median <= 15 ms) with the detector's defaults: "
                          "%.2f ms %s\n",
                          t.total.median, t.total.median <= 15.0 ? "PASS" : "FAIL");
            }
          }
        }
      }
    }
  }
  for (const Frame& frame : frames) TimeRefinement(frame, reps);
  return 0;
}

}  // namespace
}  // namespace bench
}  // namespace tag_amcl

int main(int argc, char** argv) { return tag_amcl::bench::RunReportingErrors("tag_detection_bench", tag_amcl::bench::Main, argc, argv); }
