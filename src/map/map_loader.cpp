#include "tag_amcl/map/map_loader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "tag_amcl/common/yaml_file.h"

namespace tag_amcl {
namespace {

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

[[noreturn]] void Fail(const std::string& file, const std::string& what) {
  throw MapLoadError("map " + file + ": " + what);
}

double ReadNumber(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node node = root[key];
  if (!node) Fail(file, "missing field '" + key + "'");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(file, "field '" + key + "' must be a number");
  }
  if (!std::isfinite(value)) Fail(file, "field '" + key + "' must be finite");
  return value;
}

}  // namespace

MapMetadata LoadMapMetadata(const std::string& yaml_path) {
  YAML::Node root;
  std::string why;
  if (!ReadYamlMapping(yaml_path, &root, &why)) Fail(yaml_path, why);

  MapMetadata meta;
  if (!root["image"]) Fail(yaml_path, "missing field 'image'");
  try {
    meta.image = root["image"].as<std::string>();
  } catch (const YAML::Exception&) {
    Fail(yaml_path, "field 'image' must be a file name");
  }
  if (meta.image.empty()) Fail(yaml_path, "field 'image' is empty");

  meta.resolution = ReadNumber(root, "resolution", yaml_path);
  if (meta.resolution <= 0.0) Fail(yaml_path, "field 'resolution' must be > 0");

  const YAML::Node origin = root["origin"];
  if (!origin) Fail(yaml_path, "missing field 'origin'");
  if (!origin.IsSequence() || origin.size() != 3) {
    Fail(yaml_path, "field 'origin' must be a list [x, y, yaw]");
  }
  double xyz[3];
  for (int k = 0; k < 3; ++k) {
    try {
      xyz[k] = origin[k].as<double>();
    } catch (const YAML::Exception&) {
      Fail(yaml_path, "field 'origin' must hold three numbers");
    }
    if (!std::isfinite(xyz[k])) Fail(yaml_path, "field 'origin' must hold finite numbers");
  }
  meta.origin = Pose2(xyz[0], xyz[1], xyz[2]);

  if (root["negate"]) {
    try {
      meta.negate = root["negate"].as<int>() != 0;
    } catch (const YAML::Exception&) {
      try {
        meta.negate = root["negate"].as<bool>();
      } catch (const YAML::Exception&) {
        Fail(yaml_path, "field 'negate' must be 0 or 1");
      }
    }
  }
  meta.occupied_thresh = ReadNumber(root, "occupied_thresh", yaml_path);
  meta.free_thresh = ReadNumber(root, "free_thresh", yaml_path);
  if (meta.occupied_thresh < 0.0 || meta.occupied_thresh > 1.0) {
    Fail(yaml_path, "field 'occupied_thresh' must be in [0, 1]");
  }
  if (meta.free_thresh < 0.0 || meta.free_thresh > 1.0) {
    Fail(yaml_path, "field 'free_thresh' must be in [0, 1]");
  }
  if (meta.free_thresh > meta.occupied_thresh) {
    Fail(yaml_path, "free_thresh (" + std::to_string(meta.free_thresh) +
                        ") must be <= occupied_thresh (" +
                        std::to_string(meta.occupied_thresh) + ")");
  }
  if (root["mode"]) {
    meta.mode = root["mode"].as<std::string>("");
    if (meta.mode != "trinary" && meta.mode != "scale" && meta.mode != "raw") {
      Fail(yaml_path, "field 'mode' must be trinary, scale or raw (got '" + meta.mode + "')");
    }
  }
  return meta;
}

OccupancyMap MapFromImage(const unsigned char* pixels, int width, int height, int stride,
                          const MapMetadata& meta, bool has_alpha, const unsigned char* alpha) {
  std::vector<int8_t> cells(static_cast<size_t>(width) * height, -1);
  for (int row = 0; row < height; ++row) {
    // Image row 0 is the top of the map; grid row 0 is the bottom.
    const int j = height - 1 - row;
    for (int i = 0; i < width; ++i) {
      int value = pixels[static_cast<size_t>(row) * stride + i];
      if (meta.negate) value = 255 - value;
      int8_t& cell = cells[static_cast<size_t>(j) * width + i];
      if (meta.mode == "raw") {
        // map_server stores the raw byte; values above 100 make no sense in
        // an OccupancyGrid and are clamped.
        cell = static_cast<int8_t>(value > 100 ? 100 : value);
        continue;
      }
      // map_server: dark is occupied (after negate); a fully transparent
      // pixel between the thresholds is unknown even in scale mode.
      const bool transparent = has_alpha && alpha[static_cast<size_t>(row) * stride + i] == 0;
      const double occ = (255.0 - value) / 255.0;
      if (occ > meta.occupied_thresh) {
        cell = 100;
      } else if (occ < meta.free_thresh) {
        cell = 0;
      } else if (meta.mode == "scale" && !transparent) {
        const double ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        cell = static_cast<int8_t>(1 + 98 * ratio);
      } else {
        cell = -1;
      }
    }
  }
  return OccupancyMap(width, height, meta.resolution, meta.origin, std::move(cells));
}

OccupancyMap LoadMapFromYaml(const std::string& yaml_path) {
  const MapMetadata meta = LoadMapMetadata(yaml_path);
  const std::string image_path =
      meta.image[0] == '/' ? meta.image : DirectoryOf(yaml_path) + "/" + meta.image;
  std::ifstream probe(image_path);
  if (!probe) Fail(yaml_path, "image '" + image_path + "' does not exist or cannot be read");
  const cv::Mat raw = cv::imread(image_path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) Fail(yaml_path, "image '" + image_path + "' is not a readable image");
  if (raw.depth() != CV_8U) Fail(yaml_path, "image '" + image_path + "' must have 8-bit pixels");

  cv::Mat gray;
  cv::Mat alpha;
  switch (raw.channels()) {
    case 1: gray = raw; break;
    case 3: cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY); break;
    case 4:
      cv::cvtColor(raw, gray, cv::COLOR_BGRA2GRAY);
      cv::extractChannel(raw, alpha, 3);
      break;
    default: Fail(yaml_path, "image '" + image_path + "' has an unsupported channel count");
  }
  // map_server averages channels; cvtColor weights them. For the gray maps
  // in use both agree; colour maps differ slightly and that is accepted.
  if (!gray.isContinuous()) gray = gray.clone();
  if (!alpha.empty() && !alpha.isContinuous()) alpha = alpha.clone();
  if (gray.cols == 0 || gray.rows == 0) Fail(yaml_path, "image '" + image_path + "' is empty");
  return MapFromImage(gray.data, gray.cols, gray.rows, static_cast<int>(gray.step[0]), meta,
                      !alpha.empty(), alpha.empty() ? nullptr : alpha.data);
}

}  // namespace tag_amcl
