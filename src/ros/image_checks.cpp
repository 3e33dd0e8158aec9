#include "tag_amcl/ros/image_checks.h"

#include <sensor_msgs/image_encodings.h>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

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
    return FormatNumbers("%.0fx%.0f pixels (each side 1 to %.0f)", msg.width, msg.height, kMaxImageSide);
  }
  const double row_bytes = static_cast<double>(msg.width) * channels * bit_depth / 8.0;
  if (msg.step < row_bytes) {
    return FormatNumbers("step %.0f is less than a row of pixels (%.0f bytes)", msg.step, row_bytes);
  }
  const double expected = static_cast<double>(msg.step) * msg.height;
  if (static_cast<double>(msg.data.size()) != expected) {
    return FormatNumbers("%.0f bytes of data, but step x height = %.0f", static_cast<double>(msg.data.size()), expected);
  }
  return "";
}

std::string CompressedImageProblem(const sensor_msgs::CompressedImage& msg) {
  const std::vector<uint8_t>& d = msg.data;
  if (d.empty()) return "no data (format '" + msg.format + "')";
  const bool jpeg = d.size() >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF;
  const bool png = d.size() >= 8 && d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G';
  if (!jpeg && !png) {
    return FormatNumbers("%.0f bytes that are neither JPEG nor PNG", static_cast<double>(d.size())) + " (format '" +
           msg.format + "')";
  }
  if (jpeg && !(d.size() >= 4 && d[d.size() - 2] == 0xFF && d[d.size() - 1] == 0xD9)) {
    return FormatNumbers("a JPEG of %.0f bytes without its end marker (truncated)", static_cast<double>(d.size()));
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
  return FormatNumbers("image is %.0fx%.0f but camera_info says %.0fx", w, h, width) + FormatNumbers("%.0f (not decoded)", height);
}

}  // namespace tag_amcl
