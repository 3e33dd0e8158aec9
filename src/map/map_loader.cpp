#include "tag_amcl/map/map_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <vector>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/yaml_file.h"
#include "tag_amcl/map/map_image.h"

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

namespace {

// Width and height from a PNG's or PGM's header (false for other formats or a
// header too short to tell), so that a huge map is refused before decoding.
bool ImageSizeFromHeader(std::istream& in, int* width, int* height) {
  in.clear();
  in.seekg(0);
  char magic[8] = {0};
  in.read(magic, 8);
  if (in.gcount() == 8 && static_cast<unsigned char>(magic[0]) == 0x89 && magic[1] == 'P' && magic[2] == 'N' &&
      magic[3] == 'G') {
    // PNG: the IHDR chunk follows the signature; width and height big-endian.
    unsigned char ihdr[16];
    in.read(reinterpret_cast<char*>(ihdr), 16);
    if (in.gcount() != 16) return false;
    const auto be32 = [&](int at) {
      return (static_cast<uint32_t>(ihdr[at]) << 24) | (ihdr[at + 1] << 16) | (ihdr[at + 2] << 8) | ihdr[at + 3];
    };
    const uint32_t w = be32(8), h = be32(12);
    *width = static_cast<int>(std::min<uint32_t>(w, INT32_MAX));
    *height = static_cast<int>(std::min<uint32_t>(h, INT32_MAX));
    return true;
  }
  if (magic[0] == 'P' && (magic[1] == '2' || magic[1] == '5')) {
    // PGM: "P5", then width and height as text, with # comments allowed.
    in.clear();
    in.seekg(2);
    long long values[2] = {0, 0};
    for (long long& v : values) {
      int c = in.get();
      while (c != EOF && (std::isspace(c) || c == '#')) {
        if (c == '#') {
          while (c != EOF && c != '\n') c = in.get();
        }
        c = in.get();
      }
      if (c == EOF || !std::isdigit(c)) return false;
      while (c != EOF && std::isdigit(c) && v < INT32_MAX) {
        v = v * 10 + (c - '0');
        c = in.get();
      }
    }
    *width = static_cast<int>(std::min<long long>(values[0], INT32_MAX));
    *height = static_cast<int>(std::min<long long>(values[1], INT32_MAX));
    return true;
  }
  return false;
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
  if (meta.resolution < kMinMapResolution || meta.resolution > kMaxMapResolution) {
    Fail(yaml_path, "field 'resolution' (" + FormatNumber(meta.resolution) + " m/cell) must be in [" +
                        FormatNumber(kMinMapResolution) + ", " + FormatNumber(kMaxMapResolution) + "] m/cell");
  }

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
    // 0 or 1 as map_server reads it, or a YAML boolean; a quoted string
    // ('yes', "1") is text, not a flag.
    const YAML::Node negate = root["negate"];
    bool ok = negate.IsScalar() && negate.Tag() != "!";
    if (ok) {
      try {
        const int value = negate.as<int>();
        ok = value == 0 || value == 1;
        meta.negate = value == 1;
      } catch (const YAML::Exception&) {
        try {
          meta.negate = negate.as<bool>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
      }
    }
    if (!ok) Fail(yaml_path, "field 'negate' must be 0 or 1 (or true / false)");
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
  // Refuse a map too large before decoding allocates it.
  int header_width = 0, header_height = 0;
  if (ImageSizeFromHeader(probe, &header_width, &header_height) &&
      static_cast<double>(header_width) * header_height > kMaxMapCells) {
    Fail(yaml_path, "image '" + image_path + "' is " + std::to_string(header_width) + "x" +
                        std::to_string(header_height) + " cells, more than " + FormatNumber(kMaxMapCells) +
                        " (a map of that size does not fit in memory with its likelihood field)");
  }
  MapImage image;
  try {
    image = ReadMapImage(image_path);
  } catch (const std::runtime_error& e) {
    Fail(yaml_path, "image '" + image_path + "' " + e.what());
  }
  if (static_cast<double>(image.width) * image.height > kMaxMapCells) {
    Fail(yaml_path, "image '" + image_path + "' is " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + " cells, more than " + FormatNumber(kMaxMapCells));
  }
  // map_server averages colour channels; the weights here are cvtColor's (as
  // before this reader). For the gray maps in use both agree.
  return MapFromImage(image.gray.data(), image.width, image.height, image.width, meta, !image.alpha.empty(),
                      image.alpha.empty() ? nullptr : image.alpha.data());
}

}  // namespace tag_amcl
