#pragma once
// Checks of incoming images before the tag localizer converts or decodes
// them (as message_checks.h for stamps and scans): each returns why the
// image cannot be used ("" when it can), in words a log line can carry.

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <string>

#include "tag_amcl/camera/camera_calibration.h"

namespace tag_amcl {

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
