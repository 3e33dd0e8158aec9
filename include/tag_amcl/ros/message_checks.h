#pragma once
// Checks of incoming messages before anything uses them. Each returns why
// the message cannot be used ("" when it can), in words a log line can carry.

#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>

#include <string>

#include "tag_amcl/camera/camera_calibration.h"

namespace tag_amcl {

// Seconds from `reference` to `stamp`. ros::Time's own subtraction throws for
// stamps more than 2^31 s apart (a corrupt or uninitialised header); this
// cannot.
inline double SecondsAfter(const ros::Time& stamp, const ros::Time& reference) {
  return stamp.toSec() - reference.toSec();
}

// A stamp more than max_ahead seconds after the clock `now` (a driver with a
// broken clock, a corrupt header) or taken before there is a clock at all
// (use_sim_time without /clock). Such a stamp must never become the
// reference that later messages are compared with.
std::string StampProblem(const ros::Time& stamp, const ros::Time& now, double max_ahead);

// The most beams a scan may have: planar lasers give up to a few thousand.
constexpr size_t kMaxScanBeams = 16384;

// Geometry a scan must have: finite angle_min / angle_increment / range_min /
// range_max, range_min < range_max, angle_increment != 0, ranges at most
// kMaxScanBeams, and the number of ranges matching (angle_max - angle_min) /
// angle_increment + 1 within one beam (drivers round either way; a negative
// increment with angle_min > angle_max is a scan sweeping clockwise).
// Intensities are not checked: they are not used (see IntensitiesProblem).
std::string LaserScanProblem(const sensor_msgs::LaserScan& msg);
// Whether any range is finite and within [range_min, range_max].
bool HasUsableRange(const sensor_msgs::LaserScan& msg);
// Intensities must be empty or one per range. Not a reason to drop the scan.
std::string IntensitiesProblem(const sensor_msgs::LaserScan& msg);

// The largest image side the tag localizer accepts (as for a calibration).
constexpr unsigned kMaxImageSide = kMaxCameraSide;

// A raw image's header must describe its data: a known encoding, width and
// height in [1, kMaxImageSide], step >= width x bytes per pixel, data exactly
// step x height bytes.
std::string ImageProblem(const sensor_msgs::Image& msg);

// A compressed image must hold data that starts like a JPEG or a PNG; a JPEG
// must end with its end-of-image marker (a truncated one decodes into a grey
// remainder).
std::string CompressedImageProblem(const sensor_msgs::CompressedImage& msg);

// Width and height a compressed image's header declares (PNG's IHDR, the
// JPEG frame header); false when the header does not say.
bool CompressedImageSize(const sensor_msgs::CompressedImage& msg, unsigned* width, unsigned* height);

// A compressed image whose header declares another size than camera_info's
// ("" when it matches or the header does not say). Checked before decoding:
// an 18 KB JPEG may declare 16000x16000 pixels, which cv::imdecode allocates
// (256 MB) and fills for seconds before the size could be compared.
std::string CompressedImageSizeProblem(const sensor_msgs::CompressedImage& msg, unsigned width,
                                       unsigned height);

}  // namespace tag_amcl
