// tag_amcl/LandmarkMeasurementModel: the Siemiątkowska landmark model
// (laser lines, omnicamera vertical edges, their intersections, eq. 3
// weighting, main-direction heading) as a measurement plugin of
// tag_amcl_node. All the work is in the core's LandmarkReweighter
// (features/landmark_reweighter.h); this shell reads ~<name>/ parameters,
// builds or loads the feature map, takes omnicamera frames from
// `omnicam/image_raw` (their vertical edges are detected as each frame
// arrives, so an update only reads the bearings) and the odometry at their
// stamps from tf, and publishes what each update did on ~<name>/status (and,
// while subscribed, its lines and point landmarks at the estimate on
// ~<name>/lines and ~<name>/points). Parameters:
// include/tag_amcl/ros/landmark_plugin_params.h, docs/features.md.
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_msgs/KeyValue.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <sensor_msgs/Image.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/feature_map_io.h"
#include "tag_amcl/features/landmark_reweighter.h"
#include "tag_amcl/ros/landmark_clouds.h"
#include "tag_amcl/ros/landmark_plugin_params.h"
#include "tag_amcl/ros/measurement_model.h"
#include "tag_amcl/ros/param_reader.h"

namespace tag_amcl {

namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string all;
  for (const std::string& s : items) all += (all.empty() ? "" : "; ") + s;
  return all;
}

std::string StripSlash(std::string frame) {
  while (!frame.empty() && frame.front() == '/') frame.erase(frame.begin());
  return frame;
}

diagnostic_msgs::KeyValue Value(const char* key, double value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  kv.value = text;
  return kv;
}

}  // namespace

class LandmarkMeasurementModel : public MeasurementModel {
 public:
  std::string parameterDefaultsYaml() const override {
    ValueParamReader defaults({}, "defaults");
    std::vector<std::string> errors;
    LoadLandmarkPluginParams(&defaults, &errors, "");
    return ParamValuesYaml("landmark_plugin", defaults.values());
  }
  void initialize(const std::string& name, ros::NodeHandle nh, ros::NodeHandle private_nh,
                  std::shared_ptr<const OccupancyMap> map) override {
    name_ = name;
    map_ = std::move(map);
    if (!map_ || map_->empty()) throw std::runtime_error("no map to build the feature map from");

    RosParamReader reader(private_nh);
    std::vector<std::string> errors;
    const std::string package_dir = ros::package::getPath("tag_amcl");
    params_ = LoadLandmarkPluginParams(&reader, &errors, package_dir);
    if (!errors.empty()) throw std::runtime_error("invalid parameters under " + private_nh.getNamespace() + ": " + Join(errors));
    for (const std::string& key : reader.unusedKeys()) {
      ROS_WARN("tag_amcl: parameter %s/%s is not a parameter of %s (ignored)", private_nh.getNamespace().c_str(),
               key.c_str(), name.c_str());
    }

    // The node's frames (its private namespace is the parent of ours).
    ros::NodeHandle node_private("~");
    node_private.param<std::string>("odom_frame_id", odom_frame_, "odom");
    node_private.param<std::string>("base_frame_id", base_frame_, "base_link");
    node_private.param<std::string>("global_frame_id", global_frame_, "map");
    global_frame_ = StripSlash(global_frame_);
    odom_frame_ = StripSlash(odom_frame_);
    base_frame_ = StripSlash(base_frame_);

    // Feature map: loaded, or built from the occupancy map.
    std::shared_ptr<FeatureMap> features;
    std::string origin;
    try {
      if (!params_.feature_map_file.empty()) {
        features = std::make_shared<FeatureMap>(LoadFeatureMap(params_.feature_map_file));
        origin = "loaded from " + params_.feature_map_file;
      } else {
        features = std::make_shared<FeatureMap>(BuildFeatureMap(*map_, params_.feature_map));
        origin = "built from the occupancy map";
      }
      if (!params_.save_feature_map.empty()) SaveFeatureMap(*features, params_.save_feature_map);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("feature map: ") + e.what());
    }
    try {
      core_ = std::make_unique<LandmarkReweighter>(params_.reweighter, features, name);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("invalid parameters: ") + e.what());
    }
    ROS_INFO("tag_amcl: %s: feature map %s: %zu lines, %zu points%s", name.c_str(), origin.c_str(),
             features->lines().size(), features->points().size(),
             params_.save_feature_map.empty() ? "" : (", saved to " + params_.save_feature_map).c_str());

    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    if (params_.reweighter.use_omnicam) {
      try {
        calibration_ = LoadOmniCameraCalibration(params_.omnicam_calibration);
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("omnicam_calibration: ") + e.what());
      }
      if (params_.has_omnicam_mount) setCamera(params_.omnicam_mount, "parameters");
      image_sub_ = nh.subscribe(params_.image_topic, 3, &LandmarkMeasurementModel::imageReceived, this);
    }
    status_pub_ = private_nh.advertise<diagnostic_msgs::DiagnosticStatus>("status", 10);
    lines_pub_ = private_nh.advertise<sensor_msgs::PointCloud2>("lines", 2);
    points_pub_ = private_nh.advertise<sensor_msgs::PointCloud2>("points", 2);
    ROS_INFO("tag_amcl: %s: %s, heading correction %s (sigma %.2f deg)", name.c_str(),
             params_.reweighter.use_omnicam ? ("lines + omnicamera edges from " + nh.resolveName(params_.image_topic)).c_str()
                                            : "lines only",
             params_.reweighter.heading_correction ? "on" : "off", params_.reweighter.heading_sigma * 180.0 / M_PI);
  }

  bool headingHint(const ReweightContext& context, const ParticleSet& particles, HeadingHint* hint) override {
    handOverFrame(context);
    return core_->headingHint(context, particles, hint);
  }

  bool reweight(const ReweightContext& context, ParticleSet* particles) override {
    handOverFrame(context);
    const bool reweighted = core_->reweight(context, particles);
    publishStatus();
    publishClouds(context);
    return reweighted;
  }

  std::string name() const override { return name_; }

 private:
  void setCamera(const Pose2& mount, const char* source) {
    try {
      core_->setOmniCamera(calibration_, mount);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("omnicamera: ") + e.what());
    }
    ROS_INFO("tag_amcl: %s: omnicamera at (%.3f, %.3f, %.1f deg) in %s (from %s)", name_.c_str(), mount.x, mount.y,
             mount.yaw * 180.0 / M_PI, base_frame_.c_str(), source);
  }

  void imageReceived(const sensor_msgs::ImageConstPtr& msg) {
    if (!core_->hasOmniCamera()) {
      // The mount from tf, once: base_frame <- the images' frame.
      geometry_msgs::TransformStamped t;
      try {
        t = tf_buffer_->lookupTransform(base_frame_, StripSlash(msg->header.frame_id), ros::Time(0));
      } catch (const tf2::TransformException& e) {
        ROS_WARN_THROTTLE(5.0, "tag_amcl: %s: no omnicamera mount yet (tf %s <- %s: %s); lines only until it comes",
                          name_.c_str(), base_frame_.c_str(), msg->header.frame_id.c_str(), e.what());
        return;
      }
      double roll, pitch, yaw;
      tf2::Quaternion q;
      tf2::fromMsg(t.transform.rotation, q);
      tf2::Matrix3x3(q).getRPY(roll, pitch, yaw);
      if (std::fabs(roll) > 0.02 || std::fabs(pitch) > 0.02) {
        ROS_WARN("tag_amcl: %s: the omnicamera's axis is tilted (roll %.1f, pitch %.1f deg); the model takes it vertical",
                 name_.c_str(), roll * 180.0 / M_PI, pitch * 180.0 / M_PI);
      }
      try {
        setCamera(Pose2(t.transform.translation.x, t.transform.translation.y, yaw), "tf");
      } catch (const std::exception& e) {
        ROS_ERROR_THROTTLE(5.0, "tag_amcl: %s: %s", name_.c_str(), e.what());
        return;
      }
    }
    const OmniCameraCalibration& c = calibration_;
    if (static_cast<int>(msg->width) != c.width || static_cast<int>(msg->height) != c.height) {
      ROS_WARN_THROTTLE(5.0, "tag_amcl: %s: omnicamera image %ux%u, the calibration is %dx%d: frame ignored",
                        name_.c_str(), msg->width, msg->height, c.width, c.height);
      return;
    }
    // The edges now, once per frame: the update then only reads them.
    cv_bridge::CvImageConstPtr image;
    try {
      image = cv_bridge::toCvShare(msg, "mono8");
    } catch (const cv_bridge::Exception& e) {
      ROS_WARN_THROTTLE(5.0, "tag_amcl: %s: omnicamera image (%s) not convertible to mono8: %s", name_.c_str(),
                        msg->encoding.c_str(), e.what());
      return;
    }
    Frame frame;
    frame.stamp = msg->header.stamp;
    frame.id = ++frame_count_;
    try {
      core_->detectEdges(image->image, &frame.edges);
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5.0, "tag_amcl: %s: omnicamera frame ignored: %s", name_.c_str(), e.what());
      return;
    }
    frames_.push_back(std::move(frame));
    while (frames_.size() > 8) frames_.pop_front();
  }

  // The frame nearest the scan goes to the core, with the odometry at its stamp.
  void handOverFrame(const ReweightContext& context) {
    if (frames_.empty() || !core_->hasOmniCamera()) return;
    size_t best = 0;
    for (size_t k = 1; k < frames_.size(); ++k) {
      if (std::fabs(frames_[k].stamp.toSec() - context.stamp) <
          std::fabs(frames_[best].stamp.toSec() - context.stamp)) {
        best = k;
      }
    }
    const Frame& frame = frames_[best];
    if (frame.id == handed_id_) return;
    const double stamp = frame.stamp.toSec();
    if (std::fabs(stamp - context.stamp) > params_.reweighter.max_frame_age) return;
    Pose2 odom;
    bool has_odom = false;
    try {
      const geometry_msgs::TransformStamped t =
          tf_buffer_->lookupTransform(odom_frame_, base_frame_, frame.stamp, ros::Duration(params_.tf_timeout));
      odom = Pose2(t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation));
      has_odom = true;
    } catch (const tf2::TransformException& e) {
      ++frames_without_odom_;
      ROS_WARN_THROTTLE(10.0, "tag_amcl: %s: no odometry at an omnicamera frame's stamp (%s): its bearings are "
                        "used without motion compensation", name_.c_str(), e.what());
    }
    core_->setOmniEdges(frame.edges, stamp, has_odom ? &odom : nullptr);
    handed_id_ = frame.id;
  }

  void publishStatus() {
    const LandmarkUpdateStats& s = core_->lastUpdate();
    diagnostic_msgs::DiagnosticStatus status;
    status.name = name_;
    status.hardware_id = "tag_amcl/LandmarkMeasurementModel";
    status.level = s.reweighted ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
    char text[160];
    std::snprintf(text, sizeof(text), "%s: %d lines, %d edges, %d points (%d used)%s", s.reweighted ? "reweighted" : "no usable feature",
                  s.lines, s.edges, s.points, s.features_used, s.heading_offered ? ", heading hint" : "");
    status.message = text;
    status.values = {Value("stamp", s.stamp),
                     Value("updates", s.updates),
                     Value("reweighted_updates", s.reweighted_updates),
                     Value("heading_hints", s.heading_hints),
                     Value("lines", s.lines),
                     Value("edges", s.edges),
                     Value("points", s.points),
                     Value("features_used", s.features_used),
                     Value("frame_used", s.frame_used ? 1 : 0),
                     Value("frame_age", s.frame_age),
                     Value("frames_without_odometry", frames_without_odom_),
                     Value("heading_valid", s.heading_valid ? 1 : 0),
                     Value("heading_offset_deg", s.heading_offset * 180.0 / M_PI),
                     Value("heading_confidence", s.heading_confidence),
                     Value("extract_ms", s.extract_ms),
                     Value("weight_ms", s.weight_ms),
                     Value("heading_ms", s.heading_ms),
                     Value("frames_detected", s.frames_detected),
                     Value("frame_ms", s.frame_ms)};
    status_pub_.publish(status);
  }

  // What this update saw, at the estimate it was weighed against; built only
  // for a subscriber (the update's cost is unchanged otherwise).
  void publishClouds(const ReweightContext& context) {
    if (!context.has_estimate) return;
    const bool lines = lines_pub_.getNumSubscribers() > 0, points = points_pub_.getNumSubscribers() > 0;
    if (!lines && !points) return;
    const LandmarkObservation& seen = core_->lastObservation();
    const ros::Time stamp(context.stamp);
    if (lines) lines_pub_.publish(LineCloud(seen.lines, context.estimate, global_frame_, stamp));
    if (points) points_pub_.publish(PointLandmarkCloud(seen.points, context.estimate, global_frame_, stamp));
  }

  std::string name_;
  std::shared_ptr<const OccupancyMap> map_;
  LandmarkPluginParams params_;
  std::unique_ptr<LandmarkReweighter> core_;
  OmniCameraCalibration calibration_;
  std::string odom_frame_, base_frame_, global_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber image_sub_;
  ros::Publisher status_pub_, lines_pub_, points_pub_;
  // The last frames' edges (detected on arrival), for the one nearest a scan.
  struct Frame {
    ros::Time stamp;
    uint64_t id = 0;
    std::vector<VerticalEdgeBearing> edges;
  };
  std::deque<Frame> frames_;
  uint64_t frame_count_ = 0;
  uint64_t handed_id_ = 0;  // the frame last given to the core (0: none)
  int frames_without_odom_ = 0;
};

}  // namespace tag_amcl

PLUGINLIB_EXPORT_CLASS(tag_amcl::LandmarkMeasurementModel, tag_amcl::MeasurementModel)
