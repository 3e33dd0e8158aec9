#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "tag_amcl/ros/param_reader.h"

namespace tag_amcl {
namespace fuzz {

std::string RepoPath(const std::string& relative) { return std::string(TAG_AMCL_REPO) + "/" + relative; }

namespace {
struct Scratch {
  std::string path;
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/tag_amcl_fuzz.XXXXXX";
    if (!mkdtemp(&pattern[0])) throw std::runtime_error("mkdtemp " + pattern);
    path = pattern;
  }
  ~Scratch() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};
}  // namespace

const std::string& ScratchDir() {
  static Scratch scratch;
  return scratch.path;
}

std::string WriteScratchFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = ScratchDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  return path;
}

std::string WriteScratchFile(const std::string& name, const std::string& text) {
  return WriteScratchFile(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

std::pair<std::string, std::string> SplitInput(const uint8_t* data, size_t size) {
  static const std::string kSeparator = "\n#FUZZ-SPLIT#\n";
  const std::string all(reinterpret_cast<const char*>(data), size);
  const size_t at = all.find(kSeparator);
  if (at == std::string::npos) return {all, ""};
  return {all.substr(0, at), all.substr(at + kSeparator.size())};
}

const LocalizerNodeParams& NodeParams() {
  static const LocalizerNodeParams params = [] {
    YamlParamReader reader(RepoPath("config/robotino.yaml"));
    std::vector<std::string> errors;
    LocalizerNodeParams p = LoadLocalizerNodeParams(&reader, &errors);
    if (!errors.empty()) throw std::runtime_error("config/robotino.yaml: " + errors.front());
    p.localizer.filter.min_particles = 50;
    p.localizer.filter.max_particles = 200;
    p.localizer.seeding.seed_particles = 100;
    return p;
  }();
  return params;
}

std::shared_ptr<const OccupancyMap> SmallMap() {
  static const std::shared_ptr<const OccupancyMap> map = [] {
    const int w = 60, h = 40;
    std::vector<int8_t> cells(static_cast<size_t>(w) * h, 0);
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const bool border = i == 0 || j == 0 || i == w - 1 || j == h - 1;
        const bool pillar = i >= 35 && i < 40 && j >= 15 && j < 20;
        if (border || pillar) cells[static_cast<size_t>(j) * w + i] = 100;
      }
    }
    return std::make_shared<const OccupancyMap>(w, h, 0.05, Pose2(-1.0, -1.0, 0.0), std::move(cells));
  }();
  return map;
}

const TagLocalizerNodeParams& TagNodeParams() {
  static const TagLocalizerNodeParams params = [] {
    YamlParamReader reader(RepoPath("config/tag_localizer.yaml"));
    reader.set("tag_map", RepoPath("config/tags/factory.yaml"));
    std::vector<std::string> errors;
    TagLocalizerNodeParams p = LoadTagLocalizerNodeParams(&reader, &errors);
    if (!errors.empty()) throw std::runtime_error("config/tag_localizer.yaml: " + errors.front());
    p.localizer.detector.nthreads = 1;
    return p;
  }();
  return params;
}

const TagMap& FactoryTagMap() {
  static const TagMap map = LoadTagMap(RepoPath("config/tags/factory.yaml"));
  return map;
}

}  // namespace fuzz
}  // namespace tag_amcl

namespace tag_amcl {
namespace fuzz {

Eigen::Isometry3d CameraOpticalInBase() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  r << 0, 0, 1,
      -1, 0, 0,
      0, -1, 0;
  t.linear() = r;
  t.translation() = Eigen::Vector3d(0.10, 0.0, 0.45);
  return t;
}

CameraCalibration SimpleCalibration(int width, int height) {
  CameraCalibration c;
  c.width = width;
  c.height = height;
  c.distortion_model = "plumb_bob";
  c.D.assign(5, 0.0);
  const double f = 0.75 * width;
  c.K << f, 0, width / 2.0, 0, f, height / 2.0, 0, 0, 1;
  c.P.setZero();
  c.P.block<3, 3>(0, 0) = c.K;
  return c;
}

void ProcessGrayFrame(const cv::Mat& gray, std::unique_ptr<TagFrameLocalizer>* localizer) {
  const CameraCalibration calibration = SimpleCalibration(gray.cols, gray.rows);
  if (!ValidateCameraCalibration(calibration).empty()) return;
  if (!*localizer) {
    *localizer = std::make_unique<TagFrameLocalizer>(FactoryTagMap(), TagNodeParams().localizer, calibration);
  } else if ((*localizer)->calibration().width != gray.cols || (*localizer)->calibration().height != gray.rows) {
    (*localizer)->setCalibration(calibration);
  }
  const TagFrameResult result = (*localizer)->process(gray, CameraOpticalInBase());
  Reached(result.tags.empty() ? "processed" : "tags");
}

}  // namespace fuzz
}  // namespace tag_amcl

namespace tag_amcl {
namespace fuzz {

static std::vector<std::pair<std::string, FuzzEntry>>& MutableTargets() {
  static std::vector<std::pair<std::string, FuzzEntry>> targets;
  return targets;
}

bool RegisterTarget(const char* name, FuzzEntry entry) {
  MutableTargets().emplace_back(name, entry);
  return true;
}

const std::vector<std::pair<std::string, FuzzEntry>>& Targets() { return MutableTargets(); }

static std::map<std::string, int>& MutableReached() {
  static std::map<std::string, int> reached;
  return reached;
}

void Refused(const std::exception& e) {
  if (std::getenv("TAG_AMCL_FUZZ_VERBOSE")) std::fprintf(stderr, "refused: %s\n", e.what());
}

void Reached(const char* stage) { ++MutableReached()[stage]; }

std::map<std::string, int> TakeReached() {
  std::map<std::string, int> out;
  out.swap(MutableReached());
  return out;
}

}  // namespace fuzz
}  // namespace tag_amcl
