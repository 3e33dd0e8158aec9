#pragma once
// Shared pieces of the libFuzzer harnesses (test/fuzz/fuzz_*.cpp): a scratch
// directory per process for the inputs that are files, and the small map,
// localizer and tag localizer the message harnesses feed, configured from the
// repository's own config files as the nodes are.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/map/occupancy_map.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/tag_localizer_node_params.h"
#include "tag_amcl/tags/tag_frame_localizer.h"

namespace tag_amcl {
namespace fuzz {

// The repository root (compiled in).
std::string RepoPath(const std::string& relative);

// A directory of this process's own under $TMPDIR, removed at exit.
const std::string& ScratchDir();
// Writes bytes to ScratchDir()/name, returns the path.
std::string WriteScratchFile(const std::string& name, const uint8_t* data, size_t size);
std::string WriteScratchFile(const std::string& name, const std::string& text);

// Splits an input at the first "\n#FUZZ-SPLIT#\n" into (before, after); no
// separator: (all, "").
std::pair<std::string, std::string> SplitInput(const uint8_t* data, size_t size);

// tag_amcl_node's parameters from config/robotino.yaml, fewer particles so
// that one update costs well under a millisecond.
const LocalizerNodeParams& NodeParams();
// A 60 x 40 cell box (5 cm cells) with a pillar, origin (-1, -1).
std::shared_ptr<const OccupancyMap> SmallMap();

// tag_localizer_node's parameters from config/tag_localizer.yaml (one
// detector thread) and the factory's tag map.
const TagLocalizerNodeParams& TagNodeParams();
const TagMap& FactoryTagMap();

}  // namespace fuzz
}  // namespace tag_amcl

#include <cstring>
#include <map>
#include <vector>

namespace tag_amcl {
namespace fuzz {

// The harnesses' binary input layouts are read by InputReader and written
// (by seed_maker) with InputWriter: little-endian fixed-size values, strings
// as a uint16 length and the bytes; a reader past the end returns zeros.
class InputReader {
 public:
  InputReader(const uint8_t* data, size_t size) : p_(data), n_(size) {}
  template <typename T>
  T take() {
    T v{};
    if (n_ >= sizeof(T)) {
      std::memcpy(&v, p_, sizeof(T));
      p_ += sizeof(T);
      n_ -= sizeof(T);
    } else {
      n_ = 0;
    }
    return v;
  }
  std::string string() {
    size_t len = take<uint16_t>();
    if (len > n_) len = n_;
    std::string s(reinterpret_cast<const char*>(p_), len);
    p_ += len;
    n_ -= len;
    return s;
  }
  size_t remaining() const { return n_; }
  std::vector<uint8_t> rest() {
    std::vector<uint8_t> out(p_, p_ + n_);
    p_ += n_;
    n_ = 0;
    return out;
  }

 private:
  const uint8_t* p_;
  size_t n_;
};

class InputWriter {
 public:
  template <typename T>
  void put(T v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void string(const std::string& s) {
    put<uint16_t>(static_cast<uint16_t>(s.size()));
    out_ += s;
  }
  void bytes(const void* data, size_t size) { out_.append(static_cast<const char*>(data), size); }
  const std::string& data() const { return out_; }

 private:
  std::string out_;
};

// The layouts (field by field, in order):
//   scan:            float angle_min, angle_max, angle_increment, time_increment, scan_time,
//                    range_min, range_max; uint8 mount (0 level, 1 upside down, 2 turned 90 deg,
//                    3 tilted); uint32 ranges; that many float ranges; the rest float intensities
//   camera_info:     uint32 width, height; string distortion_model; uint8 count; count double D;
//                    9 double K; 9 double R; 12 double P; uint8 frame (0 none, else the seed frame)
//   image:           uint32 width, height, step; uint8 is_bigendian; string encoding;
//                    uint32 camera_info width, height (0: the image's); the rest: data
//   compressed:      string format; uint32 camera_info width, height (0 or over 1920x1080: 640x360);
//                    the rest: data
// Files (map YAML + image) are the YAML text, "\n#FUZZ-SPLIT#\n", the image bytes.

// camera_optical_frame in base_link: the scenarios' C920 mount (0.10, 0, 0.45), level.
Eigen::Isometry3d CameraOpticalInBase();

// A pinhole calibration of width x height (fx = fy = 0.75 width, centred, no distortion).
CameraCalibration SimpleCalibration(int width, int height);

// `gray` through TagFrameLocalizer::process as tag_localizer_node's
// processFrame takes a frame of the camera_info size: with a
// SimpleCalibration of its size (nothing when that is invalid), *localizer
// created on the first frame and recalibrated when the size changes;
// Reached("processed"), or "tags" when it found some.
void ProcessGrayFrame(const cv::Mat& gray, std::unique_ptr<TagFrameLocalizer>* localizer);

}  // namespace fuzz
}  // namespace tag_amcl

// A harness's entry point. In the fuzzer build (test/fuzz/CMakeLists.txt) it
// is libFuzzer's LLVMFuzzerTestOneInput; with TAG_AMCL_FUZZ_REPLAY (the
// catkin build's fuzz_corpus_test) every harness is linked into one gtest
// that replays the committed corpora, each registered under its name.
namespace tag_amcl {
namespace fuzz {
using FuzzEntry = int (*)(const uint8_t*, size_t);
bool RegisterTarget(const char* name, FuzzEntry entry);
// Counts how far inputs got ("decoded", "processed", ...): the replay test
// prints the counts, showing that the seeds reach the deep end of a harness.
void Reached(const char* stage);
std::map<std::string, int> TakeReached();
// With TAG_AMCL_FUZZ_VERBOSE set, prints why an input was refused.
void Refused(const std::exception& e);
const std::vector<std::pair<std::string, FuzzEntry>>& Targets();
}  // namespace fuzz
}  // namespace tag_amcl

#ifdef TAG_AMCL_FUZZ_REPLAY
#define TAG_AMCL_FUZZ_TARGET(name)                                                                   \
  static int name##_entry(const uint8_t* data, size_t size);                                        \
  static const bool name##_registered = ::tag_amcl::fuzz::RegisterTarget(#name, name##_entry);      \
  static int name##_entry(const uint8_t* data, size_t size)
#else
#define TAG_AMCL_FUZZ_TARGET(name) extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
#endif
