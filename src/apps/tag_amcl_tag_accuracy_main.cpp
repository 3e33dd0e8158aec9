// tag_amcl_tag_accuracy: the first paper's Fig. 19 experiment (§4.4) on
// rendered images. The robot stands in front of two tags at each distance of
// a scenario (scenarios/distance_sweep.yaml: its camera 1..5 m from the
// wall), the C920 image is rendered with fresh pixel noise for every
// repetition, and the real pipeline runs on it: AprilTagDetector, then
// TagPoseEstimator + ObserveTagInBase, then the single-tag (eqs. 13-15, one
// row per tag), dual-tag (eqs. 5-12) and multi-tag solvers. Writes one CSV
// row per (distance, repetition, method) with the true and the estimated
// base_link pose, and one per (distance, repetition, tag) with the true and
// the measured tag pose in base_link. tools/tag_accuracy_experiment.py runs
// it and makes the statistics, the table and the figure.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/command_line.h"
#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/camera_renderer.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/world.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "tag_amcl/tags/dual_tag_solver.h"
#include "tag_amcl/tags/multi_tag_solver.h"
#include "tag_amcl/tags/single_tag_solver.h"
#include "tag_amcl/tags/tag_map.h"
#include "tag_amcl/tags/tag_pose_estimator.h"
#include "tag_amcl/tags/tag_solver_params.h"

namespace {

using tag_amcl::Pose2;

void Usage() {
  std::cerr
      << "usage: tag_amcl_tag_accuracy --scenario SCENARIO.yaml --output-dir DIR\n"
         "         [--repetitions N] [--distances D1,D2,...] [--seed N]\n"
         "         [--jitter-xy M] [--jitter-yaw-deg DEG] [--quad-decimate F] [--no-refine-corners]\n"
         "         [--dual-pair ID_A,ID_B] [--add-tag ID,X,Y,Z,YAW_DEG]... [--save-images]\n"
         "         [--tag-supersampling N] [--noise-sigma GREY]\n"
         "Writes DIR/poses.csv (one row per distance, repetition and method: single:<id>,\n"
         "dual, multi) and DIR/tags.csv (one row per distance, repetition and tag).\n"
         "Distances are camera-to-tag-plane distances (m); by default the scenario's\n"
         "standing poses (consecutive equal waypoints). Each repetition renders a new\n"
         "image (new pixel noise) with the robot placed again: uniform jitter of\n"
         "+-jitter-xy (default 0.02 m) in x and y and +-jitter-yaw-deg (default 1) in yaw;\n"
         "errors are taken against each repetition's true pose. --add-tag puts one more\n"
         "tag (same family and size) into the world and the tag map; --tag-supersampling\n"
         "and --noise-sigma override the scenario's camera rendering (diagnostics);\n"
         "--no-refine-corners keeps libapriltag's corners (no pattern alignment).\n";
}

[[noreturn]] void Fail(const std::string& message) {
  std::cerr << "tag_amcl_tag_accuracy: " << message << "\n";
  std::exit(1);
}

std::vector<double> ParseList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) {
      Fail(option + ": '" + item + "' is not a number");
    }
    out.push_back(v);
  }
  return out;
}

// splitmix64 of (seed, stream, index): independent noise for every frame.
uint64_t FrameSeed(uint64_t seed, uint64_t stream, uint64_t index) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + (stream + 1) * 0xd1b54a32d192ed03ULL +
               (index + 1) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Yaw of a frame's z axis projected onto the floor: the direction a tag faces.
double NormalYaw(const Eigen::Isometry3d& tag) {
  const Eigen::Vector3d z = tag.linear().col(2);
  return std::atan2(z.y(), z.x());
}

// The poses where the path stands still (two consecutive equal waypoints).
std::vector<Pose2> StandingPoses(const tag_amcl::Scenario& scenario) {
  std::vector<Pose2> out;
  const auto& w = scenario.waypoints;
  for (size_t k = 1; k < w.size(); ++k) {
    const Pose2& a = w[k - 1].pose;
    const Pose2& b = w[k].pose;
    if (std::abs(a.x - b.x) < 1e-9 && std::abs(a.y - b.y) < 1e-9 &&
        std::abs(tag_amcl::AngleDiff(a.yaw, b.yaw)) < 1e-9) {
      out.push_back(a);
    }
  }
  return out;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.7g", v);
  return buffer;
}

struct Options {
  std::string scenario_path, output_dir;
  int repetitions = 30;
  std::vector<double> distances;  // empty: the scenario's standing poses
  bool has_seed = false, save_images = false;
  uint64_t seed = 0;
  double jitter_xy = 0.02;                 // m
  double jitter_yaw = 1.0 * M_PI / 180.0;  // rad
  double quad_decimate = -1.0;             // <= 0: the detector's default
  bool refine_corners = true;
  double noise_sigma = -1.0;               // < 0: the scenario's
  int tag_supersampling = 0;               // 0: the scenario's
  std::vector<int> dual_pair;              // empty: the world's first two tags
  std::vector<std::vector<double>> added_tags;  // ID, X, Y, Z, YAW_DEG each
};

// Exits 0 on --help, 2 on a usage error, 1 on a bad value.
Options ParseOptions(int argc, char** argv) {
  Options o;
  tag_amcl::CommandLine args(argc, argv);
  // The value after the option as a list of numbers, or as one.
  auto list = [&] { return ParseList(args.value(), args.option()); };
  auto number = [&] {
    const std::vector<double> v = list();
    if (v.size() != 1) Fail(args.option() + " takes one number");
    return v[0];
  };
  try {
    while (args.next()) {
      if (args.is("--scenario")) o.scenario_path = args.value();
      else if (args.is("--output-dir")) o.output_dir = args.value();
      else if (args.is("--repetitions")) o.repetitions = static_cast<int>(number());
      else if (args.is("--distances")) o.distances = list();
      else if (args.is("--seed")) {
        o.seed = std::strtoull(args.value().c_str(), nullptr, 10);
        o.has_seed = true;
      } else if (args.is("--jitter-xy")) o.jitter_xy = number();
      else if (args.is("--jitter-yaw-deg")) o.jitter_yaw = number() * M_PI / 180.0;
      else if (args.is("--quad-decimate")) o.quad_decimate = number();
      else if (args.is("--no-refine-corners")) o.refine_corners = false;
      else if (args.is("--dual-pair")) {
        const std::vector<double> v = list();
        if (v.size() != 2) Fail("--dual-pair takes two tag ids, ID_A,ID_B");
        o.dual_pair = {static_cast<int>(v[0]), static_cast<int>(v[1])};
      } else if (args.is("--add-tag")) {
        const std::vector<double> v = list();
        if (v.size() != 5) Fail("--add-tag takes ID,X,Y,Z,YAW_DEG");
        o.added_tags.push_back(v);
      } else if (args.is("--tag-supersampling")) o.tag_supersampling = static_cast<int>(number());
      else if (args.is("--noise-sigma")) o.noise_sigma = number();
      else if (args.is("--save-images")) o.save_images = true;
      else if (args.isHelp()) {
        Usage();
        std::exit(0);
      } else {
        std::cerr << "tag_amcl_tag_accuracy: unknown option " << args.option() << "\n";
        Usage();
        std::exit(2);
      }
    }
  } catch (const std::invalid_argument& e) {  // an option without its value
    Fail(e.what());
  }
  if (o.scenario_path.empty() || o.output_dir.empty()) {
    Usage();
    std::exit(2);
  }
  if (o.repetitions < 1) Fail("--repetitions (" + std::to_string(o.repetitions) + ") must be >= 1");
  if (!(o.jitter_xy >= 0.0) || !(o.jitter_yaw >= 0.0)) Fail("--jitter-xy and --jitter-yaw-deg must be >= 0");
  for (double d : o.distances) {
    if (!(d > 0.0)) Fail("--distances: " + Num(d) + " must be > 0");
  }
  return o;
}

// The tag map is the world's truth: every tag exactly where it is drawn.
tag_amcl::TagMap TagMapOfWorld(const tag_amcl::World& world) {
  tag_amcl::TagMap tag_map;
  for (const tag_amcl::WorldTag& t : world.tags()) {
    tag_amcl::TagMapEntry entry;
    entry.id = t.id;
    entry.family = t.family;
    entry.size = t.size;
    entry.x = t.tag_in_map.translation().x();
    entry.y = t.tag_in_map.translation().y();
    entry.z = t.tag_in_map.translation().z();
    entry.yaw = NormalYaw(t.tag_in_map);
    entry.station = t.station;
    tag_map.add(entry);
  }
  return tag_map;
}

// One measured tag: what the pose estimator made of a detection.
struct MeasuredTag {
  tag_amcl::TagObservation observation;
  double decision_margin = NAN;
  double reprojection_px = NAN;
};

// One solver's answer for one frame.
struct MethodResult {
  std::string method;  // single:<id> | dual | multi
  tag_amcl::TagPoseSolution solution;
};

class Experiment {
 public:
  Experiment(const Options& options, const tag_amcl::Scenario& scenario, const tag_amcl::World& world)
      : options_(options),
        world_(world),
        tag_map_(TagMapOfWorld(world)),
        optical_in_base_(scenario.camera.camera_in_base.toIsometry() * tag_amcl::OpticalFrameInBodyFrame()),
        renderer_(scenario.camera.render, scenario.camera.calibration, optical_in_base_, world),
        detector_(DetectorParams(options, tag_map_)),
        estimator_(scenario.camera.calibration),
        solver_rng_(FrameSeed(options.seed, 2, 0)) {
    detector_.setCalibration(scenario.camera.calibration);
    std::vector<int> pair = options.dual_pair;
    if (pair.empty()) {
      if (tag_map_.size() < 2) Fail(options.scenario_path + ": the dual-tag solver needs two tags");
      pair = {tag_map_.entries()[0].id, tag_map_.entries()[1].id};
    }
    const std::string& family = tag_map_.entries()[0].family;
    dual_a_ = tag_map_.find(pair[0], family);
    dual_b_ = tag_map_.find(pair[1], family);
    if (!dual_a_ || !dual_b_) {
      Fail("--dual-pair: tag " + std::to_string(pair[0]) + " or " + std::to_string(pair[1]) + " is not in the world");
    }
  }

  // Distance = the camera's distance to the dual pair's plane, along the
  // pair's normal (the first tag's).
  double cameraDistance(const Pose2& base_in_map) const {
    const Eigen::Vector3d a(dual_a_->x, dual_a_->y, dual_a_->z), b(dual_b_->x, dual_b_->y, dual_b_->z);
    const Eigen::Vector3d normal(std::cos(dual_a_->yaw), std::sin(dual_a_->yaw), 0.0);
    const Eigen::Vector3d camera = (tag_amcl::ToIsometry3(base_in_map) * optical_in_base_).translation();
    return (camera - 0.5 * (a + b)).dot(normal);
  }

  // Renders the frame seen from `truth` with noise from `noise_rng`, then
  // detects, measures and solves.
  void runFrame(const Pose2& truth, tag_amcl::Rng* noise_rng, std::vector<MeasuredTag>* measured,
                std::vector<MethodResult>* results) {
    const auto t0 = std::chrono::steady_clock::now();
    renderer_.render(truth, noise_rng, &image_);
    const auto t1 = std::chrono::steady_clock::now();
    if (image_.channels() == 3) {
      cv::cvtColor(image_, gray_, cv::COLOR_BGR2GRAY);
    } else {
      gray_ = image_;
    }
    measured->clear();
    for (const tag_amcl::TagDetection& d : detector_.detect(gray_)) {
      const tag_amcl::TagMapEntry* entry = tag_map_.find(d.id, d.family);
      if (!entry) continue;
      Eigen::Isometry3d tag_in_camera;
      MeasuredTag m;
      std::string why_not;
      if (!estimator_.estimate(d, entry->size, &tag_in_camera, &m.reprojection_px, &why_not)) {
        std::cerr << "tag " << d.id << " seen from (" << Num(truth.x) << ", " << Num(truth.y)
                  << "): no pose (" << why_not << ")\n";
        continue;
      }
      m.observation = tag_amcl::ObserveTagInBase(d, tag_in_camera, optical_in_base_);
      m.decision_margin = d.decision_margin;
      measured->push_back(m);
    }
    solve(*measured, results);
    const auto t2 = std::chrono::steady_clock::now();
    render_ms_.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    pipeline_ms_.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }

  // Whether the tag's four detection corners project into the image.
  bool inView(const tag_amcl::WorldTag& tag, const Pose2& base_in_map) const {
    const Eigen::Isometry3d map_in_camera = (tag_amcl::ToIsometry3(base_in_map) * optical_in_base_).inverse();
    const tag_amcl::PinholeCameraModel& model = renderer_.model();
    for (const Eigen::Vector3d& corner : tag.cornersInMap()) {
      Eigen::Vector2d pixel;
      if (!model.project(map_in_camera * corner, &pixel) || pixel.x() < 0 || pixel.y() < 0 ||
          pixel.x() > model.width() - 1 || pixel.y() > model.height() - 1) {
        return false;
      }
    }
    return true;
  }

  const tag_amcl::World& world() const { return world_; }
  const cv::Mat& image() const { return image_; }
  const tag_amcl::PinholeCameraModel& model() const { return renderer_.model(); }
  const std::vector<double>& renderMs() const { return render_ms_; }
  const std::vector<double>& pipelineMs() const { return pipeline_ms_; }

 private:
  static tag_amcl::AprilTagDetectorParams DetectorParams(const Options& options, const tag_amcl::TagMap& tag_map) {
    tag_amcl::AprilTagDetectorParams params;
    if (tag_map.empty()) Fail(options.scenario_path + ": the world has no tags");
    params.family = tag_map.entries()[0].family;
    if (options.quad_decimate > 0.0) params.quad_decimate = options.quad_decimate;
    params.refine_corners = options.refine_corners;
    return params;
  }

  // single:<id> for every tag of the map (refused when it was not measured),
  // dual on the pair, multi on everything measured.
  void solve(const std::vector<MeasuredTag>& measured, std::vector<MethodResult>* results) {
    results->clear();
    std::vector<tag_amcl::TagObservation> observations;
    for (const MeasuredTag& m : measured) observations.push_back(m.observation);
    auto find = [&](int id) -> const tag_amcl::TagObservation* {
      for (const tag_amcl::TagObservation& o : observations) {
        if (o.id == id) return &o;
      }
      return nullptr;
    };
    for (const tag_amcl::TagMapEntry& entry : tag_map_.entries()) {
      const tag_amcl::TagObservation* o = find(entry.id);
      results->push_back({"single:" + std::to_string(entry.id),
                          o ? tag_amcl::SolveSingleTag(*o, entry, params_)
                            : tag_amcl::TagPoseSolution::Refuse("tag not detected")});
    }
    const tag_amcl::TagObservation* a = find(dual_a_->id);
    const tag_amcl::TagObservation* b = find(dual_b_->id);
    results->push_back({"dual", a && b ? tag_amcl::SolveDualTag(*a, *dual_a_, *b, *dual_b_, params_)
                                       : tag_amcl::TagPoseSolution::Refuse("a tag of the dual pair was not detected")});
    results->push_back({"multi", tag_amcl::SolveMultiTag(observations, tag_map_, params_, solver_rng_)});
  }

  const Options& options_;
  const tag_amcl::World& world_;
  const tag_amcl::TagMap tag_map_;
  const Eigen::Isometry3d optical_in_base_;
  tag_amcl::CameraRenderer renderer_;
  tag_amcl::AprilTagDetector detector_;
  const tag_amcl::TagPoseEstimator estimator_;
  const tag_amcl::TagSolverParams params_;
  tag_amcl::Rng solver_rng_;
  const tag_amcl::TagMapEntry* dual_a_ = nullptr;
  const tag_amcl::TagMapEntry* dual_b_ = nullptr;
  cv::Mat image_, gray_;
  std::vector<double> render_ms_, pipeline_ms_;
};

// Where the robot stands: the scenario's standing poses, or with
// --distances the first of them moved along its heading (it faces the tags
// there, so stepping back by s adds s to the distance).
std::vector<Pose2> Stations(const Options& options, const tag_amcl::Scenario& scenario, const Experiment& experiment) {
  std::vector<Pose2> standing = StandingPoses(scenario);
  if (standing.empty() && !scenario.waypoints.empty()) standing.push_back(scenario.waypoints[0].pose);
  if (standing.empty()) Fail(options.scenario_path + ": needs a waypoint path (the robot's standing poses)");
  if (options.distances.empty()) return standing;
  const Pose2 reference = standing[0];
  const double d0 = experiment.cameraDistance(reference);
  std::vector<Pose2> out;
  for (double d : options.distances) {
    const double s = d - d0;
    out.push_back({reference.x - s * std::cos(reference.yaw), reference.y - s * std::sin(reference.yaw),
                   reference.yaw});
  }
  return out;
}

void WritePoseRows(double distance, int rep, const Pose2& truth, const std::vector<MethodResult>& results,
                   std::ostream& out) {
  for (const MethodResult& r : results) {
    const tag_amcl::TagPoseSolution& sol = r.solution;
    const bool ok = sol.ok;
    out << Num(distance) << ',' << rep << ',' << r.method << ',' << (ok ? 1 : 0) << ','
        << (ok ? sol.used_ids.size() : 0) << ',' << Num(truth.x) << ',' << Num(truth.y) << ',' << Num(truth.yaw)
        << ',' << Num(ok ? sol.base_in_map.x : NAN) << ',' << Num(ok ? sol.base_in_map.y : NAN) << ','
        << Num(ok ? sol.base_in_map.yaw : NAN) << ',' << Num(ok ? std::sqrt(sol.covariance(0, 0)) : NAN) << ','
        << Num(ok ? std::sqrt(sol.covariance(1, 1)) : NAN) << ',' << Num(ok ? std::sqrt(sol.covariance(2, 2)) : NAN)
        << ',' << Quoted(ok ? "" : sol.why_not) << '\n';
  }
}

// Every tag of the world: its true pose in base_link against the measurement.
void WriteTagRows(double distance, int rep, const Pose2& truth, const std::vector<MeasuredTag>& measured,
                  const Experiment& experiment, std::ostream& out) {
  const Eigen::Isometry3d map_in_base = tag_amcl::ToIsometry3(truth).inverse();
  for (const tag_amcl::WorldTag& t : experiment.world().tags()) {
    const Eigen::Isometry3d tag_in_base = map_in_base * t.tag_in_map;
    const MeasuredTag* m = nullptr;
    for (const MeasuredTag& candidate : measured) {
      if (candidate.observation.id == t.id) m = &candidate;
    }
    out << Num(distance) << ',' << rep << ',' << t.id << ',' << (experiment.inView(t, truth) ? 1 : 0) << ','
        << (m ? 1 : 0) << ',' << Num(m ? m->decision_margin : NAN) << ',' << Num(m ? m->reprojection_px : NAN) << ','
        << Num(m ? m->observation.range() : NAN) << ',' << Num(m ? m->observation.incidence : NAN) << ','
        << Num(tag_in_base.translation().x()) << ',' << Num(tag_in_base.translation().y()) << ','
        << Num(NormalYaw(tag_in_base)) << ',' << Num(m ? m->observation.position_in_base.x() : NAN) << ','
        << Num(m ? m->observation.position_in_base.y() : NAN) << ','
        << Num(m ? m->observation.normal_yaw_in_base : NAN) << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options options = ParseOptions(argc, argv);
  try {
    tag_amcl::Scenario scenario = tag_amcl::LoadScenario(options.scenario_path);
    if (!options.has_seed) options.seed = scenario.seed;
    if (!scenario.camera.enabled) Fail(options.scenario_path + ": sensors.camera is disabled");
    if (options.tag_supersampling > 0) scenario.camera.render.tag_supersampling = options.tag_supersampling;
    if (options.noise_sigma >= 0.0) scenario.camera.render.noise_sigma = options.noise_sigma;
    for (const std::vector<double>& t : options.added_tags) {
      tag_amcl::WorldTagParams tag;
      tag.id = static_cast<int>(t[0]);
      if (!scenario.world.tags.empty()) {  // same family and size as the scenario's own
        tag.family = scenario.world.tags[0].family;
        tag.size = scenario.world.tags[0].size;
      }
      tag.pose_in_map = tag_amcl::Pose3{t[1], t[2], t[3], 0.0, 0.0, t[4] * M_PI / 180.0};
      scenario.world.tags.push_back(tag);
    }
    const tag_amcl::World world(scenario.world, tag_amcl::LoadMapFromYaml(scenario.world.map_yaml));
    Experiment experiment(options, scenario, world);
    const std::vector<Pose2> stations = Stations(options, scenario, experiment);

    const std::string poses_path = options.output_dir + "/poses.csv";
    const std::string tags_path = options.output_dir + "/tags.csv";
    std::ofstream poses(poses_path), tags(tags_path);
    if (!poses) Fail(poses_path + ": cannot write (does the directory exist?)");
    if (!tags) Fail(tags_path + ": cannot write");
    poses << "distance,repetition,method,ok,n_tags,true_x,true_y,true_yaw,est_x,est_y,est_yaw,"
             "sigma_x,sigma_y,sigma_yaw,why_not\n";
    tags << "distance,repetition,id,visible,detected,decision_margin,reprojection_px,range,incidence,"
            "true_x,true_y,true_normal_yaw,est_x,est_y,est_normal_yaw\n";

    std::vector<MeasuredTag> measured;
    std::vector<MethodResult> results;
    for (size_t s = 0; s < stations.size(); ++s) {
      const double distance = experiment.cameraDistance(stations[s]);
      for (int rep = 0; rep < options.repetitions; ++rep) {
        // The robot placed again (jitter) and a new image (noise), each from
        // its own stream: the same seed gives the same CSV.
        const uint64_t frame = s * 1000003ULL + static_cast<uint64_t>(rep);
        tag_amcl::Rng jitter_rng(FrameSeed(options.seed, 0, frame));
        tag_amcl::Rng noise_rng(FrameSeed(options.seed, 1, frame));
        const double jx = jitter_rng.uniform(-options.jitter_xy, options.jitter_xy);
        const double jy = jitter_rng.uniform(-options.jitter_xy, options.jitter_xy);
        const double jyaw = jitter_rng.uniform(-options.jitter_yaw, options.jitter_yaw);
        const Pose2 truth(stations[s].x + jx, stations[s].y + jy, tag_amcl::NormalizeAngle(stations[s].yaw + jyaw));
        experiment.runFrame(truth, &noise_rng, &measured, &results);
        WritePoseRows(distance, rep, truth, results, poses);
        WriteTagRows(distance, rep, truth, measured, experiment, tags);
        if (options.save_images && rep == 0) {
          char name[64];
          std::snprintf(name, sizeof(name), "/image_%.2fm.png", distance);
          if (!cv::imwrite(options.output_dir + name, experiment.image())) {
            Fail(options.output_dir + name + ": cannot write");
          }
        }
      }
      std::printf("distance %.3f m: %d frames\n", distance, options.repetitions);
    }
    if (!poses || !tags) Fail("writing " + poses_path + " or " + tags_path + " failed");
    std::printf("frames: %zu, %dx%d; median render %.1f ms, median detection + pose + solvers %.1f ms\n"
                "wrote %s and %s\n",
                experiment.renderMs().size(), experiment.model().width(), experiment.model().height(),
                Median(experiment.renderMs()), Median(experiment.pipelineMs()), poses_path.c_str(), tags_path.c_str());
  } catch (const std::exception& e) {
    Fail(e.what());
  }
  return 0;
}
