#include "tag_amcl/ros/message_checks.h"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstdio>

namespace tag_amcl {

namespace {

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

}  // namespace

std::string StampProblem(const ros::Time& stamp, const ros::Time& now, double max_ahead) {
  if (now.isZero()) return "there is no clock yet (use_sim_time is set and nothing publishes /clock)";
  const double ahead = SecondsAfter(stamp, now);
  if (ahead > max_ahead) {
    return Format("stamped %.3f, %.1f s ahead of the clock (%.3f)", stamp.toSec(), ahead, now.toSec());
  }
  return "";
}

std::string LaserScanProblem(const sensor_msgs::LaserScan& msg) {
  if (!std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_max) || !std::isfinite(msg.angle_increment)) {
    return Format("angle_min %g, angle_max %g, angle_increment %g must be finite", msg.angle_min,
                  msg.angle_max, msg.angle_increment);
  }
  if (msg.angle_increment == 0.0f) return "angle_increment is 0";
  if (!std::isfinite(msg.range_min) || !std::isfinite(msg.range_max) || !(msg.range_min < msg.range_max) ||
      !(msg.range_max > 0.0f)) {
    return Format("range_min %g, range_max %g: both finite, range_min < range_max, range_max > 0",
                  msg.range_min, msg.range_max);
  }
  if (msg.ranges.size() > kMaxScanBeams) {
    return Format("%.0f ranges (at most %.0f)", static_cast<double>(msg.ranges.size()),
                  static_cast<double>(kMaxScanBeams));
  }
  if (msg.ranges.empty()) return "";  // nothing to place; the node says "no usable range"
  const double span = static_cast<double>(msg.angle_max) - msg.angle_min;
  const double beams = span / msg.angle_increment + 1.0;
  if (!(std::fabs(beams - static_cast<double>(msg.ranges.size())) <= 1.0 + 1e-3 * beams)) {
    return Format("%.0f ranges, but angle_min %g .. angle_max in steps of angle_increment gives %.1f",
                  static_cast<double>(msg.ranges.size()), msg.angle_min, beams) +
           (beams < 0.0 ? " (angle_increment has the wrong sign)" : " (ranges and angles disagree)");
  }
  return "";
}

bool HasUsableRange(const sensor_msgs::LaserScan& msg) {
  for (float r : msg.ranges) {
    if (std::isfinite(r) && r >= msg.range_min && r <= msg.range_max) return true;
  }
  return false;
}

std::string IntensitiesProblem(const sensor_msgs::LaserScan& msg) {
  if (msg.intensities.empty() || msg.intensities.size() == msg.ranges.size()) return "";
  return Format("%.0f intensities for %.0f ranges (ignored)", static_cast<double>(msg.intensities.size()),
                static_cast<double>(msg.ranges.size()));
}

std::string ImageProblem(const sensor_msgs::Image& msg) {
  namespace enc = sensor_msgs::image_encodings;
  int channels = 0;
  int bit_depth = 0;
  try {
    channels = enc::numChannels(msg.encoding);
    bit_depth = enc::bitDepth(msg.encoding);
  } catch (const std::exception&) {
    return "unknown encoding '" + msg.encoding + "'";
  }
  if (msg.width == 0 || msg.height == 0 || msg.width > kMaxImageSide || msg.height > kMaxImageSide) {
    return Format("%.0fx%.0f pixels (each side 1 to %.0f)", msg.width, msg.height, kMaxImageSide);
  }
  const double row_bytes = static_cast<double>(msg.width) * channels * bit_depth / 8.0;
  if (msg.step < row_bytes) {
    return Format("step %.0f is less than a row of pixels (%.0f bytes)", msg.step, row_bytes);
  }
  const double expected = static_cast<double>(msg.step) * msg.height;
  if (static_cast<double>(msg.data.size()) != expected) {
    return Format("%.0f bytes of data, but step x height = %.0f", static_cast<double>(msg.data.size()), expected);
  }
  return "";
}

std::string CompressedImageProblem(const sensor_msgs::CompressedImage& msg) {
  const std::vector<uint8_t>& d = msg.data;
  if (d.empty()) return "no data (format '" + msg.format + "')";
  const bool jpeg = d.size() >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF;
  const bool png = d.size() >= 8 && d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G';
  if (!jpeg && !png) {
    return Format("%.0f bytes that are neither JPEG nor PNG", static_cast<double>(d.size())) + " (format '" +
           msg.format + "')";
  }
  if (jpeg && !(d.size() >= 4 && d[d.size() - 2] == 0xFF && d[d.size() - 1] == 0xD9)) {
    return Format("a JPEG of %.0f bytes without its end marker (truncated)", static_cast<double>(d.size()));
  }
  return "";
}

bool CompressedImageSize(const sensor_msgs::CompressedImage& msg, unsigned* width, unsigned* height) {
  const std::vector<uint8_t>& d = msg.data;
  const auto be16 = [&](size_t at) { return static_cast<unsigned>(d[at] << 8 | d[at + 1]); };
  if (d.size() >= 24 && d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G' && d[12] == 'I' &&
      d[13] == 'H' && d[14] == 'D' && d[15] == 'R') {
    *width = be16(16) << 16 | be16(18);
    *height = be16(20) << 16 | be16(22);
    return true;
  }
  if (!(d.size() >= 4 && d[0] == 0xFF && d[1] == 0xD8)) return false;
  // JPEG: the segments before the scan, up to the frame header (SOF0..15
  // but DHT C4, JPG C8, DAC CC): length, precision, height, width.
  size_t at = 2;
  while (at + 4 <= d.size()) {
    if (d[at] != 0xFF) return false;
    const uint8_t marker = d[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return false;  // end, or the scan before any frame header
    const size_t length = be16(at + 2);
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      if (length < 7 || at + 9 > d.size()) return false;
      *height = be16(at + 5);
      *width = be16(at + 7);
      return true;
    }
    if (length < 2) return false;
    at += 2 + length;
  }
  return false;
}

std::string CompressedImageSizeProblem(const sensor_msgs::CompressedImage& msg, unsigned width,
                                       unsigned height) {
  unsigned w = 0, h = 0;
  if (!CompressedImageSize(msg, &w, &h) || (w == width && h == height)) return "";
  return Format("image is %.0fx%.0f but camera_info says %.0fx", w, h, width) + Format("%.0f (not decoded)", height);
}

}  // namespace tag_amcl
