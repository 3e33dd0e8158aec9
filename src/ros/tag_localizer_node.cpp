#include "tag_amcl/ros/tag_localizer_node.h"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tag_amcl/ros/image_checks.h"
#include "tag_amcl/ros/message_checks.h"
#include "tag_amcl/ros/msg_conversion.h"
#include "tag_amcl/ros/node_constants.h"
#include "tag_amcl/ros/tag_msg_conversion.h"

namespace tag_amcl {
namespace {

std::string JoinErrors(const std::vector<std::string>& errors) {
  std::string all;
  for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
  return all;
}

std::string StripSlash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

// The first frames of a start or of a bag often come before their
// camera_info: skipping them is only worth a warning when it lasts (s, wall).
constexpr double kCameraInfoGrace = 2.0;

}  // namespace

TagLocalizerNode::TagLocalizerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), image_transport_(nh) {
  RosParamReader reader(private_nh_);
  std::vector<std::string> errors;
  params_ = LoadTagLocalizerNodeParams(&reader, &errors);
  if (!errors.empty()) throw std::runtime_error("invalid parameters: " + JoinErrors(errors));
  for (const std::string& key : reader.unusedKeys()) {
    ROS_WARN("tag_localizer: parameter ~%s is not a tag_localizer parameter (ignored)", key.c_str());
  }
  try {
    tag_map_ = LoadTagMap(params_.tag_map);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("~tag_map: ") + e.what());
  }
  if (tag_map_.empty()) throw std::runtime_error("~tag_map: " + params_.tag_map + " lists no tags");

  schedule_ = DetectionSchedule(params_.tracking_detection_rate);
  status_subscriber_ = nh_.subscribe(kLocalizerStatusTopic, 1, &TagLocalizerNode::statusReceived, this);

  tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);

  seed_publisher_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>(kTagSeedTopic, 5);
  detections_publisher_ = private_nh_.advertise<tag_amcl::TagDetectionArray>("detections", 5);
  stations_publisher_ = private_nh_.advertise<tag_amcl::StationPoseArray>("stations", 5);
  marker_publisher_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 5);
  image_transport::ImageTransport private_transport(private_nh_);
  detection_image_publisher_ = private_transport.advertise("image_detections", 1);

  // Only the newest frame matters: a queue of one drops frames the detector
  // cannot keep up with instead of falling behind.
  const std::string image_topic = nh_.resolveName("image");
  const std::string info_topic = image_transport::getCameraInfoTopic(image_topic);
  camera_info_subscriber_ = nh_.subscribe(info_topic, 1, &TagLocalizerNode::cameraInfoReceived, this);
  if (params_.image_transport == "compressed") {
    compressed_subscriber_ = nh_.subscribe(image_topic + "/compressed", 1,
                                           &TagLocalizerNode::compressedImageReceived, this);
  } else {
    image_subscriber_ = image_transport_.subscribe(image_topic, 1, &TagLocalizerNode::imageReceived,
                                                   this, image_transport::TransportHints("raw"));
  }
  ROS_INFO("tag_localizer: %zu tags from %s; images on %s (%s), calibration on %s", tag_map_.size(),
           params_.tag_map.c_str(), image_topic.c_str(), params_.image_transport.c_str(),
           info_topic.c_str());
  if (params_.tracking_detection_rate > 0.0) {
    ROS_INFO("tag_localizer: every frame decoded while %s wants a seed, %.1f per second while it tracks",
             status_subscriber_.getTopic().c_str(), params_.tracking_detection_rate);
  }
}

void TagLocalizerNode::statusReceived(const tag_amcl::LocalizationStatusConstPtr& msg) {
  status_seen_ = true;
  seed_wanted_ = msg->seed_wanted;
}

bool TagLocalizerNode::frameWanted(const ros::Time& stamp) {
  const uint32_t listeners = seed_publisher_.getNumSubscribers() + detections_publisher_.getNumSubscribers() +
                             stations_publisher_.getNumSubscribers() + marker_publisher_.getNumSubscribers() +
                             detection_image_publisher_.getNumSubscribers();
  schedule_.setFilterState(status_seen_ && status_subscriber_.getNumPublishers() > 0, seed_wanted_);
  const char* mode = listeners == 0 ? "idle: nothing subscribes to the seeds or detections; frames skipped"
                     : schedule_.fullRate() ? "every frame decoded"
                                            : "the filter tracks: frames decoded at tracking_detection_rate";
  if (mode != mode_) {
    ROS_INFO("tag_localizer: %s", mode);
    mode_ = mode;
  }
  return listeners > 0 && schedule_.decode(stamp.toSec());
}

void TagLocalizerNode::cameraInfoReceived(const sensor_msgs::CameraInfoConstPtr& msg) {
  // Calibrations rarely change: rebuild only when the numbers do.
  if (camera_info_ && camera_info_->K == msg->K && camera_info_->D == msg->D &&
      camera_info_->width == msg->width && camera_info_->height == msg->height &&
      camera_info_->distortion_model == msg->distortion_model) {
    return;
  }
  const CameraCalibration calibration = FromCameraInfoMsg(*msg);
  const std::vector<std::string> problems = ValidateCameraCalibration(calibration);
  if (!problems.empty()) {
    ROS_ERROR_THROTTLE(5.0, "tag_localizer: ignoring camera_info on %s: %s",
                       camera_info_subscriber_.getTopic().c_str(), JoinErrors(problems).c_str());
    return;
  }
  try {
    if (!localizer_) {
      localizer_ = std::make_unique<TagFrameLocalizer>(tag_map_, params_.localizer, calibration);
    } else {
      localizer_->setCalibration(calibration);
    }
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "tag_localizer: ignoring camera_info: %s", e.what());
    return;
  }
  camera_info_ = msg;
  images_without_info_since_ = ros::WallTime();
  ROS_INFO("tag_localizer: camera %ux%u, fx %.1f, distortion %s", msg->width, msg->height, msg->K[0],
           msg->distortion_model.c_str());
}

void TagLocalizerNode::imageReceived(const sensor_msgs::ImageConstPtr& msg) {
  const ros::WallTime started = ros::WallTime::now();
  if (!frameWanted(msg->header.stamp)) return;
  const std::string problem = ImageProblem(*msg);
  if (!problem.empty()) {
    if (input_problems_.shouldLog(problem)) {
      ROS_ERROR("tag_localizer: ignoring a malformed image on %s: %s", image_subscriber_.getTopic().c_str(),
                problem.c_str());
    }
    return;
  }
  cv_bridge::CvImageConstPtr image;
  try {
    image = cv_bridge::toCvShare(msg, sensor_msgs::image_encodings::MONO8);
  } catch (const cv_bridge::Exception& e) {
    ROS_ERROR_THROTTLE(5.0, "tag_localizer: cannot convert a '%s' image to mono8: %s",
                       msg->encoding.c_str(), e.what());
    return;
  }
  processFrame(image->image, msg->header, started);
}

void TagLocalizerNode::compressedImageReceived(const sensor_msgs::CompressedImageConstPtr& msg) {
  const ros::WallTime started = ros::WallTime::now();
  if (!frameWanted(msg->header.stamp)) return;
  const std::string problem = CompressedImageProblem(*msg);
  if (!problem.empty()) {
    if (input_problems_.shouldLog(problem)) {
      ROS_ERROR("tag_localizer: ignoring a compressed image on %s: %s", compressed_subscriber_.getTopic().c_str(),
                problem.c_str());
    }
    return;
  }
  // Before decoding: a header declaring another size than the camera's would
  // be decoded only to be skipped, and may declare gigapixels.
  if (!camera_info_) {
    imageWithoutCameraInfo();
    return;
  }
  const std::string size_problem = CompressedImageSizeProblem(*msg, camera_info_->width, camera_info_->height);
  if (!size_problem.empty()) {
    ROS_WARN_THROTTLE(5.0, "tag_localizer: compressed image skipped: %s", size_problem.c_str());
    return;
  }
  cv::Mat gray;
  try {
    gray = cv::imdecode(msg->data, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    gray.release();
  }
  if (gray.empty()) {
    ROS_ERROR_THROTTLE(5.0, "tag_localizer: cannot decode a compressed image (format '%s', %zu bytes)",
                       msg->format.c_str(), msg->data.size());
    return;
  }
  processFrame(gray, msg->header, started);
}

bool TagLocalizerNode::cameraMount(const std_msgs::Header& header, Eigen::Isometry3d* camera_in_base) {
  try {
    *camera_in_base = ToIsometry(tf_buffer_
                                     ->lookupTransform(params_.base_frame_id, StripSlash(header.frame_id),
                                                       header.stamp, ros::Duration(params_.tf_timeout))
                                     .transform);
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(5.0, "tag_localizer: no transform from camera frame '%s' to '%s' at %.3f: %s",
                      header.frame_id.c_str(), params_.base_frame_id.c_str(), header.stamp.toSec(),
                      e.what());
    return false;
  }
  return true;
}

void TagLocalizerNode::imageWithoutCameraInfo() {
  const ros::WallTime now = ros::WallTime::now();
  if (images_without_info_since_.isZero()) images_without_info_since_ = now;
  const double waiting = (now - images_without_info_since_).toSec();
  if (waiting >= kCameraInfoGrace) {
    ROS_WARN_THROTTLE(5.0, "tag_localizer: no camera_info on %s for %.0f s of images; images skipped",
                      camera_info_subscriber_.getTopic().c_str(), waiting);
  } else {
    ROS_DEBUG("tag_localizer: no camera_info on %s yet; image skipped", camera_info_subscriber_.getTopic().c_str());
  }
}

void TagLocalizerNode::processFrame(const cv::Mat& gray, const std_msgs::Header& header,
                                    const ros::WallTime& started) {
  if (!localizer_) {
    imageWithoutCameraInfo();
    return;
  }
  // A seed stamped far ahead of the clock would be refused downstream; say
  // here which camera sends such stamps.
  const std::string stamp_problem = StampProblem(header.stamp, ros::Time::now(), kMaxStampAheadOfClock);
  if (!stamp_problem.empty()) {
    ROS_WARN_THROTTLE(5.0, "tag_localizer: image from '%s' skipped: %s", header.frame_id.c_str(),
                      stamp_problem.c_str());
    return;
  }
  if (gray.cols != static_cast<int>(camera_info_->width) ||
      gray.rows != static_cast<int>(camera_info_->height)) {
    ROS_WARN_THROTTLE(5.0, "tag_localizer: image is %dx%d but camera_info says %ux%u; image skipped",
                      gray.cols, gray.rows, camera_info_->width, camera_info_->height);
    return;
  }
  Eigen::Isometry3d camera_in_base;
  if (!cameraMount(header, &camera_in_base)) return;
  ++frames_;
  const TagFrameResult result = localizer_->process(gray, camera_in_base);

  if (result.solution.ok) {
    geometry_msgs::PoseWithCovarianceStamped seed;
    seed.header.stamp = header.stamp;  // the pose holds at the image's time
    seed.header.frame_id = params_.global_frame_id;
    seed.pose.pose = ToPoseMsg(result.solution.base_in_map);
    seed.pose.covariance = ToCovariance6(result.solution.covariance);
    seed_publisher_.publish(seed);
    if (seeds_++ == 0) {
      ROS_INFO("tag_localizer: first seed from tags %s: (%.3f, %.3f, %.3f)",
               [&] {
                 std::string ids;
                 for (int id : result.solution.used_ids) ids += (ids.empty() ? "" : ",") + std::to_string(id);
                 return ids;
               }().c_str(),
               result.solution.base_in_map.x, result.solution.base_in_map.y,
               result.solution.base_in_map.yaw);
    }
  } else if (!result.tags.empty()) {
    ROS_DEBUG("tag_localizer: no seed: %s", result.solution.why_not.c_str());
  }
  for (const TagRecord& r : result.tags) {
    if (r.known && !r.used && r.measured && result.solution.ok) {
      ROS_WARN_THROTTLE(5.0, "tag_localizer: tag %d rejected: %s", r.detection.id, r.reason.c_str());
    } else if (!r.known) {
      ROS_WARN_THROTTLE(10.0, "tag_localizer: tag %d (%s) is not in the tag map", r.detection.id,
                        r.detection.family.c_str());
    }
  }

  std_msgs::Header base_header = header;
  base_header.frame_id = params_.base_frame_id;
  tag_amcl::TagDetectionArray detections = ToTagDetectionArray(result, header);
  detections.processing_time = (ros::WallTime::now() - started).toSec();
  detections.latency = SecondsAfter(ros::Time::now(), header.stamp);
  detections_publisher_.publish(detections);
  if (!result.stations.empty()) stations_publisher_.publish(ToStationPoseArray(result, base_header));
  if (params_.publish_markers && marker_publisher_.getNumSubscribers() > 0) {
    marker_publisher_.publish(ToTagMarkers(result, base_header, params_.global_frame_id, tag_map_));
  }
  if (detection_image_publisher_.getNumSubscribers() > 0) publishDetectionImage(gray, header, result);
}

void TagLocalizerNode::publishDetectionImage(const cv::Mat& gray, const std_msgs::Header& header,
                                             const TagFrameResult& result) {
  cv_bridge::CvImage out;
  out.header = header;
  out.encoding = sensor_msgs::image_encodings::BGR8;
  cv::cvtColor(gray, out.image, cv::COLOR_GRAY2BGR);
  for (const TagRecord& r : result.tags) {
    const cv::Scalar color = r.used ? cv::Scalar(40, 200, 40) : r.known ? cv::Scalar(0, 150, 255)
                                                                         : cv::Scalar(40, 40, 230);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& a = r.detection.corners[k];
      const Eigen::Vector2d& b = r.detection.corners[(k + 1) % 4];
      cv::line(out.image, cv::Point2d(a.x(), a.y()), cv::Point2d(b.x(), b.y()), color, 2, cv::LINE_AA);
    }
    cv::putText(out.image, std::to_string(r.detection.id),
                cv::Point2d(r.detection.center.x() - 8, r.detection.center.y() + 6),
                cv::FONT_HERSHEY_SIMPLEX, 0.7, color, 2);
  }
  detection_image_publisher_.publish(out.toImageMsg());
}

}  // namespace tag_amcl
