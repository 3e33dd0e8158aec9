#pragma once
// tag_amcl_node's ROS wiring: scans (queued until their odometry tf
// arrives), odometry from tf, initial poses, tag seeds and services in; pose, particles, map -> odom tf,
// status and diagnostics out. All localization happens in tag_amcl::Localizer.

#include <boost/signals2/connection.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <pluginlib/class_loader.hpp>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/SetMap.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <tag_amcl/TagAmclConfig.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/filter/scan_driver.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/map_to_odom_stamps.h"
#include "tag_amcl/ros/measurement_model.h"
#include "tag_amcl/ros/measurement_plugin_list.h"
#include "tag_amcl/ros/pose_saver.h"
#include "tag_amcl/ros/reason_throttle.h"
#include "tag_amcl/ros/scan_queue.h"

namespace tag_amcl {

class LocalizerNode {
 public:
  // Throws std::runtime_error with one line on a bad configuration (bad
  // parameter, unreadable map file).
  LocalizerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~LocalizerNode();

 private:
  void installMap(std::shared_ptr<const OccupancyMap> map);
  void loadMeasurementPlugins(const std::shared_ptr<const OccupancyMap>& map);
  void mapReceived(const nav_msgs::OccupancyGridConstPtr& msg);
  // Checks a map message (size, resolution, origin) and installs it; false,
  // with one logged line naming `source`, when it is refused.
  bool installMapMessage(const nav_msgs::OccupancyGrid& msg, const std::string& source);
  void requestStaticMap(const ros::SteadyTimerEvent&);
  bool setMapService(nav_msgs::SetMap::Request& req, nav_msgs::SetMap::Response& res);
  void scanReceived(const sensor_msgs::LaserScanConstPtr& msg);
  void processPendingScans();
  void processScan(const sensor_msgs::LaserScanConstPtr& msg);
  void warnStaleScan(const ros::Time& stamp) const;
  void scanDropped(const sensor_msgs::LaserScanConstPtr& msg, const std::string& why);
  void pollPendingScans(const ros::SteadyTimerEvent&);
  void initialPoseReceived(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg);
  bool applyInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg, const std::string& source);
  bool globalLocalizationService(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool noMotionUpdateService(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  void tagSeedReceived(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg);
  bool submitPendingSeed();
  void reportSeedOutcome(const ScanUpdate& update);
  bool reseedService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response&);
  void watchClock(const ros::SteadyTimerEvent&);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  // dynamic_reconfigure: the new values through the loader's validation;
  // refused ones are put back into `config` (the server then shows them).
  void reconfigured(TagAmclConfig& config, uint32_t level);
  void startReconfigureServer();

  bool lookupOdomPose(const ros::Time& stamp, Pose2* odom_pose, std::string* error);
  bool laserMount(const std::string& laser_frame, const ros::Time& stamp,
                  geometry_msgs::Transform* mount);
  void resetAfterTimeJump();
  void applyStartupPose();
  void logWaitingForPose();
  void publishEstimate(const ros::Time& stamp, bool particles_changed);
  void publishMapToOdom(const ros::Time& stamp);
  void publishStatus(const ros::Time& stamp);
  // save_pose_rate: the estimate to ~initial_pose_* (amcl) and ~saved_* (ours).
  void savePoseIfDue(const ros::Time& stamp, const Pose2& odom_pose);
  // Its first save records the amcl keys as they are now (the initial pose).
  std::unique_ptr<PoseSaver> makePoseSaver() const;
  void forgetSavedPose(const std::string& why);
  // First scan after a restart: the saved pose carried by the odometry since it was saved.
  void resumeFromSavedPose(const ros::Time& stamp, const Pose2& odom_pose);

  ros::NodeHandle nh_, private_nh_;
  LocalizerNodeParams params_;
  std::vector<MeasurementPluginSpec> plugin_specs_;
  // Declared before anything holding plugin instances (localizer_ holds them
  // as reweighters), so destroyed after them: a loader destroyed first cannot
  // unload the plugin's library and leaks its class_loader (LeakSanitizer,
  // landmark_plugin.test under scripts/sanitize.sh).
  std::unique_ptr<pluginlib::ClassLoader<MeasurementModel>> plugin_loader_;
  std::unique_ptr<Localizer> localizer_;

  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  boost::signals2::scoped_connection tf_changed_;  // new tf: release waiting scans
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  MapToOdomStamps map_to_odom_stamps_{0.0};  // transform_tolerance set once loaded
  std::unique_ptr<ScanQueue> scan_queue_;
  std::unique_ptr<ScanDriver> scan_driver_;  // stale scans, odometry, Localizer::processScan
  ros::SteadyTimer scan_poll_timer_;  // runs only while scans wait for tf (or until its next tick)
  bool scan_poll_running_ = false;
  ros::Subscriber scan_subscriber_, initial_pose_subscriber_, map_subscriber_, tag_seed_subscriber_;
  ros::Publisher pose_publisher_, particle_publisher_, status_publisher_, scan_fit_publisher_;
  ros::Publisher map_publisher_, map_metadata_publisher_;
  ros::ServiceServer global_localization_server_, nomotion_server_, reseed_server_, set_map_server_;
  ros::SteadyTimer clock_timer_;
  ros::SteadyTimer static_map_timer_;  // use_map_topic false: asks static_map until it answers
  diagnostic_updater::Updater diagnostics_;

  std::map<std::string, geometry_msgs::Transform> laser_mounts_;  // static per frame
  ros::Time last_clock_;
  ros::WallTime last_particle_publish_;
  ros::WallTime last_time_jump_;
  ReasonThrottle scan_problems_{5.0};  // malformed scans: one line per fault per 5 s
  ros::Time last_scan_received_;
  bool map_received_ = false;
  LocalizationState last_state_ = LocalizationState::kUninitialized;
  bool last_seed_wanted_ = true;  // as last published on ~status
  std::unique_ptr<PoseSaver> pose_saver_;  // save_pose_rate > 0
  std::optional<SavedPoseRecord> saved_record_;  // ~saved_pose as found at start, until used
  ParamValues param_values_;  // every parameter as loaded, then as reconfigured
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<TagAmclConfig>> reconfigure_server_;
  TagAmclConfig config_;  // the values in use, as rqt_reconfigure shows them
  bool reconfigure_started_ = false;
  ros::WallTime last_pose_save_;
  bool pose_saved_ = false;       // ~initial_pose_* hold a pose this node saved
  bool resume_pending_ = false;   // started from a saved pose; carry it forward at the first scan

  // A tag seed waiting for the odometry at its stamp (tf may lag the image).
  geometry_msgs::PoseWithCovarianceStampedConstPtr pending_seed_;
  ros::Time last_seed_stamp_;  // image stamp of the last seed handed to the localizer
  uint64_t seeds_received_ = 0;
  ScanConsistency last_consistency_;  // of the last filter update
  int last_scored_beams_ = 0;         // of the last filter update
};

}  // namespace tag_amcl
