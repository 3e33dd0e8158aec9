#include "tag_amcl/ros/localizer_node.h"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <tag_amcl/LocalizationStatus.h>

#include <algorithm>
#include <stdexcept>

#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/ros/config_values.h"
#include "tag_amcl/ros/map_to_odom_stamps.h"
#include "tag_amcl/ros/message_checks.h"
#include "tag_amcl/ros/msg_conversion.h"
#include "tag_amcl/ros/node_constants.h"
#include "tag_amcl/ros/param_reader.h"
#include "tag_amcl/ros/scan_fit_cloud.h"

namespace tag_amcl {
namespace {

// s: a seed's speed and yaw rate come from the odometry over this window up to its exposure.
constexpr double kSeedMotionWindow = 0.04;

// amcl parameters that are accepted for drop-in compatibility but have no
// effect here (no need to warn about them).
const char* const kAcceptedAmclKeys[] = {"restore_defaults", "bag_scan_period"};

// A restarted node carries its saved pose forward by the odometry only if
// the odometry moved plausibly meanwhile (else it restarted too): at most
// this speed (m/s) over the time since the save, plus the slack (m).
constexpr double kMaxResumeSpeed = 3.0;
constexpr double kResumeSlack = 0.5;

std::string StripSlash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

std::string JoinErrors(const std::vector<std::string>& errors) {
  std::string all;
  for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
  return all;
}

}  // namespace

LocalizerNode::LocalizerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), diagnostics_(nh, private_nh) {
  RosParamReader reader(private_nh_);
  std::vector<std::string> errors;
  params_ = LoadLocalizerNodeParams(&reader, &errors);
  if (!errors.empty()) throw std::runtime_error("invalid parameters: " + JoinErrors(errors));
  param_values_ = reader.values();
  map_to_odom_stamps_.setTolerance(params_.transform_tolerance);
  scan_driver_ = std::make_unique<ScanDriver>(ScanDriverParams{kStaleScanAge, params_.odom_time_offset});
  XmlRpc::XmlRpcValue saved_record;
  if (private_nh_.getParam(kSavedPoseKey, saved_record)) saved_record_ = ReadSavedPose(saved_record);
  params_.global_frame_id = StripSlash(params_.global_frame_id);
  params_.odom_frame_id = StripSlash(params_.odom_frame_id);
  params_.base_frame_id = StripSlash(params_.base_frame_id);
  if (params_.localizer.motion.type == MotionModelType::kDiff ||
      params_.localizer.motion.type == MotionModelType::kOmni) {
    ROS_WARN("tag_amcl: odom_model_type '%s' is amcl's legacy model (alphas used as standard "
             "deviations); prefer '%s-corrected'",
             ToString(params_.localizer.motion.type).c_str(),
             ToString(params_.localizer.motion.type).c_str());
  }

  plugin_specs_ = ReadMeasurementPluginList(private_nh_, &errors);
  if (!errors.empty()) throw std::runtime_error("invalid parameters: " + JoinErrors(errors));
  // Unknown keys (typos) are named; the plugin list and each plugin's own
  // namespace ~<name>/... belong to the plugins.
  for (const std::string& key : reader.unusedKeys()) {
    const bool accepted = std::any_of(std::begin(kAcceptedAmclKeys), std::end(kAcceptedAmclKeys),
                                      [&key](const char* k) { return key == k; });
    const bool plugins = key == kMeasurementPluginsKey || key == kSavedPoseKey ||
                         std::any_of(plugin_specs_.begin(), plugin_specs_.end(), [&key](const MeasurementPluginSpec& p) {
                           return key == p.name || key.rfind(p.name + "/", 0) == 0;
                         });
    if (!accepted && !plugins) ROS_WARN("tag_amcl: parameter ~%s is not a tag_amcl parameter (ignored)", key.c_str());
  }
  if (!plugin_specs_.empty()) {
    plugin_loader_ = std::make_unique<pluginlib::ClassLoader<MeasurementModel>>(
        "tag_amcl", "tag_amcl::MeasurementModel");
    for (const MeasurementPluginSpec& spec : plugin_specs_) {
      if (!plugin_loader_->isClassAvailable(spec.type)) {
        std::string declared;
        for (const std::string& c : plugin_loader_->getDeclaredClasses()) {
          declared += (declared.empty() ? "" : ", ") + c;
        }
        throw std::runtime_error("measurement_plugins: '" + spec.name + "' has type '" + spec.type +
                                 "', which no package exports (declared: " +
                                 (declared.empty() ? "none" : declared) + ")");
      }
    }
  }

  tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
  // tf arrives on this node's own callback queue, not on a thread of its own
  // (which would wake every 10 ms): each new transform may release the scans
  // waiting for it, at once and in stamp order, without polling.
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_, /*spin_thread=*/false);
  tf_changed_ = tf_buffer_->_addTransformsChangedListener([this] {
    if (scan_queue_ && !scan_queue_->empty()) processPendingScans();
  });

  pose_publisher_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>(kPoseTopic, 2, true);
  particle_publisher_ = nh_.advertise<geometry_msgs::PoseArray>(kParticleCloudTopic, 2, true);
  status_publisher_ = private_nh_.advertise<tag_amcl::LocalizationStatus>(kStatusTopic, 10, true);
  scan_fit_publisher_ = private_nh_.advertise<sensor_msgs::PointCloud2>(kScanFitTopic, 2);

  if (!params_.map_file.empty()) {
    std::shared_ptr<OccupancyMap> map;
    try {
      map = std::make_shared<OccupancyMap>(LoadMapFromYaml(params_.map_file));
    } catch (const MapLoadError& e) {
      throw std::runtime_error(std::string("~map_file: ") + e.what());
    }
    map_publisher_ = nh_.advertise<nav_msgs::OccupancyGrid>(kMapTopic, 1, true);
    map_metadata_publisher_ = nh_.advertise<nav_msgs::MapMetaData>(kMapMetadataTopic, 1, true);
    const nav_msgs::OccupancyGrid grid = ToOccupancyGrid(*map, params_.global_frame_id);
    map_publisher_.publish(grid);
    map_metadata_publisher_.publish(grid.info);
    ROS_INFO("tag_amcl: loaded map %s (%dx%d cells, %.3f m/cell)", params_.map_file.c_str(),
             map->width(), map->height(), map->resolution());
    installMap(map);
  } else if (params_.use_map_topic) {
    map_subscriber_ = nh_.subscribe(kMapTopic, 1, &LocalizerNode::mapReceived, this);
    ROS_INFO("tag_amcl: no ~map_file; waiting for a map on %s", map_subscriber_.getTopic().c_str());
  } else {
    ROS_INFO("tag_amcl: no ~map_file and use_map_topic false: requesting the map from %s",
             nh_.resolveName(kStaticMapService).c_str());
    static_map_timer_ = nh_.createSteadyTimer(ros::WallDuration(0.5), &LocalizerNode::requestStaticMap, this);
  }
  set_map_server_ = nh_.advertiseService(kSetMapService, &LocalizerNode::setMapService, this);
  if (params_.save_pose_rate > 0.0) pose_saver_ = makePoseSaver();

  ScanQueue::Params queue_params;
  queue_params.target_frame = params_.odom_frame_id;
  queue_params.timeout = params_.scan_tf_timeout;
  scan_queue_ = std::make_unique<ScanQueue>(queue_params);
  scan_subscriber_ = nh_.subscribe(kScanTopic, 100, &LocalizerNode::scanReceived, this);
  // Only for scans whose tf never comes (dropped after scan_tf_timeout):
  // arriving tf releases the others.
  scan_poll_timer_ = nh_.createSteadyTimer(ros::WallDuration(0.25), &LocalizerNode::pollPendingScans,
                                           this, /*oneshot=*/false, /*autostart=*/false);

  initial_pose_subscriber_ =
      nh_.subscribe(kInitialPoseTopic, 2, &LocalizerNode::initialPoseReceived, this);
  global_localization_server_ = nh_.advertiseService(
      kGlobalLocalizationService, &LocalizerNode::globalLocalizationService, this);
  nomotion_server_ =
      nh_.advertiseService(kNoMotionUpdateService, &LocalizerNode::noMotionUpdateService, this);
  if (params_.localizer.seeding.use_tag_seeds) {
    tag_seed_subscriber_ = nh_.subscribe(kTagSeedTopic, 5, &LocalizerNode::tagSeedReceived, this);
  }
  reseed_server_ = private_nh_.advertiseService(kReseedService, &LocalizerNode::reseedService, this);

  diagnostics_.setHardwareID("none");
  diagnostics_.add("Localization", this, &LocalizerNode::diagnose);
  // Wall-clock timer: it must keep running when simulated time jumps back.
  clock_timer_ = nh_.createSteadyTimer(ros::WallDuration(0.1), &LocalizerNode::watchClock, this);
  last_clock_ = ros::Time::now();
  startReconfigureServer();
}

void LocalizerNode::startReconfigureServer() {
  // The server starts from the parameter server, clamped into the cfg's
  // ranges; the node runs on what it loaded, and says where the two differ.
  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<TagAmclConfig>>(reconfigure_mutex_, private_nh_);
  dynamic_reconfigure::Config layout;
  TagAmclConfig::__getDefault__().__toMessage__(layout);
  dynamic_reconfigure::Config loaded_message = ConfigMessageFrom(param_values_, layout);
  config_.__fromMessage__(loaded_message);
  TagAmclConfig clamped = config_;
  clamped.__clamp__();
  dynamic_reconfigure::Config clamped_message;
  clamped.__toMessage__(clamped_message);
  for (const std::string& change : ChangedValues(ConfigMessageValues(loaded_message), ConfigMessageValues(clamped_message))) {
    ROS_WARN("tag_amcl: %s: outside dynamic_reconfigure's range; the node uses the loaded value, and a live "
             "change of any parameter clamps it",
             change.c_str());
  }
  reconfigure_server_->setCallback([this](TagAmclConfig& config, uint32_t level) { reconfigured(config, level); });
  reconfigure_started_ = true;
}

void LocalizerNode::reconfigured(TagAmclConfig& config, uint32_t) {
  if (!reconfigure_started_) {  // the server's first call: show the values in use
    config = config_;
    return;
  }
  if (config.restore_defaults) {  // amcl's button
    config = TagAmclConfig::__getDefault__();
    config.restore_defaults = false;
  }
  dynamic_reconfigure::Config message;
  config.__toMessage__(message);
  ValueParamReader reader(Overlay(param_values_, message), "dynamic_reconfigure");
  std::vector<std::string> errors;
  LocalizerNodeParams next = LoadLocalizerNodeParams(&reader, &errors);
  if (errors.empty() && localizer_) {
    try {
      localizer_->reconfigure(next.localizer);
    } catch (const std::exception& e) {
      errors.push_back(e.what());
    }
  }
  if (!errors.empty()) {
    ROS_WARN("tag_amcl: reconfiguration refused, the values in use are kept: %s", JoinErrors(errors).c_str());
    config = config_;
    return;
  }
  const std::vector<std::string> changes = ChangedValues(param_values_, ConfigMessageValues(message));
  param_values_ = reader.values();
  config_ = config;
  if (changes.empty()) return;
  params_.localizer = localizer_ ? localizer_->params() : next.localizer;
  params_.transform_tolerance = next.transform_tolerance;
  map_to_odom_stamps_.setTolerance(params_.transform_tolerance);
  params_.tf_broadcast = next.tf_broadcast;
  params_.gui_publish_rate = next.gui_publish_rate;
  params_.first_map_only = next.first_map_only;
  params_.use_map_topic = next.use_map_topic;  // read at start only
  if (next.save_pose_rate != params_.save_pose_rate) {
    params_.save_pose_rate = next.save_pose_rate;
    if (params_.save_pose_rate > 0.0 && !pose_saver_) pose_saver_ = makePoseSaver();
    if (params_.save_pose_rate <= 0.0) pose_saver_.reset();
  }
  const std::string global = StripSlash(next.global_frame_id), odom = StripSlash(next.odom_frame_id),
                    base = StripSlash(next.base_frame_id);
  if (global != params_.global_frame_id || odom != params_.odom_frame_id || base != params_.base_frame_id) {
    params_.global_frame_id = global;
    params_.odom_frame_id = odom;
    params_.base_frame_id = base;
    laser_mounts_.clear();
    ScanQueue::Params queue_params;
    queue_params.target_frame = params_.odom_frame_id;
    queue_params.timeout = params_.scan_tf_timeout;
    scan_queue_ = std::make_unique<ScanQueue>(queue_params);  // waiting scans were for the old frames
  }
  std::string all;
  for (const std::string& c : changes) all += (all.empty() ? "" : ", ") + c;
  ROS_INFO("tag_amcl: reconfigured (%s); the particle set and the state %s are kept%s", all.c_str(),
           ToString(localizer_ ? localizer_->state() : LocalizationState::kUninitialized).c_str(),
           std::any_of(changes.begin(), changes.end(),
                       [](const std::string& c) { return c.rfind("use_map_topic:", 0) == 0; })
               ? "; use_map_topic takes effect at the next start"
               : "");
}

LocalizerNode::~LocalizerNode() = default;

void LocalizerNode::installMap(std::shared_ptr<const OccupancyMap> map) {
  if (map->countFree() == 0) {
    ROS_WARN("tag_amcl: the map has no free cell: global localization and recovery are disabled");
  }
  // A new map while localized: start the new filter from the estimate (amcl
  // restarts from its last saved pose), not from the startup pose.
  const bool had_estimate = localizer_ && localizer_->hasEstimate();
  const Pose2 last_pose = had_estimate ? localizer_->estimate() : Pose2();
  const Eigen::Matrix3d last_covariance =
      had_estimate ? localizer_->covariance() : Eigen::Matrix3d(Eigen::Matrix3d::Identity());
  localizer_ = std::make_unique<Localizer>(params_.localizer, map);
  loadMeasurementPlugins(map);
  map_received_ = true;
  laser_mounts_.clear();
  if (had_estimate && last_pose.isFinite() && last_covariance.allFinite()) {
    localizer_->setPose(last_pose, last_covariance);
    ROS_INFO("tag_amcl: new map: the filter restarts from the last estimate (%.3f, %.3f, %.3f)", last_pose.x,
             last_pose.y, last_pose.yaw);
    publishStatus(ros::Time::now());
  } else {
    applyStartupPose();
  }
}

void LocalizerNode::loadMeasurementPlugins(const std::shared_ptr<const OccupancyMap>& map) {
  for (const MeasurementPluginSpec& spec : plugin_specs_) {
    boost::shared_ptr<MeasurementModel> plugin;
    try {
      plugin = plugin_loader_->createInstance(spec.type);
      plugin->initialize(spec.name, nh_, ros::NodeHandle(private_nh_, spec.name), map);
    } catch (const std::exception& e) {
      throw std::runtime_error("measurement plugin '" + spec.name + "' (" + spec.type + "): " + e.what());
    }
    // The localizer holds std::shared_ptr; the boost pointer keeps the
    // plugin (and its library) alive as long as it does.
    localizer_->addReweighter(
        std::shared_ptr<MeasurementModel>(plugin.get(), [plugin](MeasurementModel*) mutable { plugin.reset(); }));
    ROS_INFO("tag_amcl: measurement plugin '%s' (%s) loaded", spec.name.c_str(), spec.type.c_str());
  }
}

void LocalizerNode::applyStartupPose() {
  // ~initial_pose_* as this node's save_pose_rate left them (not as a launch
  // file set them since): decided at the first scan, against its odometry.
  const bool saved =
      saved_record_ && params_.has_initial_pose && InitialPoseIsSaved(*saved_record_, params_.initial_pose);
  if (saved && scan_driver_->scansProcessed() == 0) {
    resume_pending_ = true;
    pose_saved_ = true;
    ROS_INFO("tag_amcl: a pose saved by a previous run (save_pose_rate) is on the parameter server: (%.3f, %.3f, "
             "%.3f); the first scan's odometry says whether it still holds",
             saved_record_->saved.pose.x, saved_record_->saved.pose.y, saved_record_->saved.pose.yaw);
    publishStatus(ros::Time::now());
    return;
  }
  if (params_.has_initial_pose) {
    localizer_->setPose(params_.initial_pose, params_.initial_covariance);
    ROS_INFO("tag_amcl: initialized at initial_pose (%.3f, %.3f, %.3f)", params_.initial_pose.x,
             params_.initial_pose.y, params_.initial_pose.yaw);
  } else if (params_.global_localization_on_start) {
    if (localizer_->globalLocalization()) ROS_INFO("tag_amcl: global localization on start");
  } else {
    logWaitingForPose();
  }
  publishStatus(ros::Time::now());
}

void LocalizerNode::logWaitingForPose() {
  ROS_INFO("tag_amcl: UNINITIALIZED; waiting for %s, %s or %s", nh_.resolveName(kInitialPoseTopic).c_str(),
           params_.localizer.seeding.use_tag_seeds ? nh_.resolveName(kTagSeedTopic).c_str() : "(tag seeds off)",
           nh_.resolveName(kGlobalLocalizationService).c_str());
}

void LocalizerNode::mapReceived(const nav_msgs::OccupancyGridConstPtr& msg) {
  if (params_.first_map_only && map_received_) return;
  installMapMessage(*msg, map_subscriber_.getTopic());
}

bool LocalizerNode::installMapMessage(const nav_msgs::OccupancyGrid& msg, const std::string& source) {
  const double cells = static_cast<double>(msg.info.width) * msg.info.height;
  if (msg.info.width == 0 || msg.info.height == 0 || cells > kMaxMapCells ||
      msg.data.size() != static_cast<size_t>(msg.info.width) * msg.info.height ||
      !(msg.info.resolution >= kMinMapResolution && msg.info.resolution <= kMaxMapResolution) ||
      !ToPose2(msg.info.origin).isFinite()) {
    ROS_ERROR("tag_amcl: ignoring malformed map from %s (%ux%u, %zu cells, resolution %g m/cell; at most %.0g "
              "cells, resolution %g to %g, a finite origin)",
              source.c_str(), msg.info.width, msg.info.height, msg.data.size(), msg.info.resolution, kMaxMapCells,
              kMinMapResolution, kMaxMapResolution);
    return false;
  }
  if (StripSlash(msg.header.frame_id) != params_.global_frame_id) {
    ROS_WARN("tag_amcl: map frame '%s' differs from global_frame_id '%s'", msg.header.frame_id.c_str(),
             params_.global_frame_id.c_str());
  }
  ROS_INFO("tag_amcl: received a %ux%u map at %.3f m/cell from %s", msg.info.width, msg.info.height,
           msg.info.resolution, source.c_str());
  try {
    installMap(std::make_shared<OccupancyMap>(FromOccupancyGrid(msg)));
  } catch (const std::exception& e) {
    ROS_ERROR("tag_amcl: map from %s: %s", source.c_str(), e.what());
    return false;
  }
  return true;
}

void LocalizerNode::requestStaticMap(const ros::SteadyTimerEvent&) {
  const std::string service = nh_.resolveName(kStaticMapService);
  nav_msgs::GetMap get_map;
  if (!ros::service::call(service, get_map)) {
    ROS_INFO_THROTTLE(10.0, "tag_amcl: waiting for the map service %s", service.c_str());
    return;
  }
  // Asked once, as amcl does: later maps come through set_map.
  static_map_timer_.stop();
  installMapMessage(get_map.response.map, service);
}

bool LocalizerNode::setMapService(nav_msgs::SetMap::Request& req, nav_msgs::SetMap::Response& res) {
  const std::string source = set_map_server_.getService();
  res.success = installMapMessage(req.map, source);
  if (!res.success) return true;
  if (map_publisher_) {  // the node publishes its map: the new one replaces it
    map_publisher_.publish(req.map);
    map_metadata_publisher_.publish(req.map.info);
  }
  // As amcl: the map, then the pose in it.
  res.success = applyInitialPose(req.initial_pose, source);
  return true;
}

bool LocalizerNode::laserMount(const std::string& laser_frame, const ros::Time& stamp,
                               geometry_msgs::Transform* mount) {
  // Lasers are fixed to the base: look the mount up once per frame (amcl).
  const auto it = laser_mounts_.find(laser_frame);
  if (it != laser_mounts_.end()) {
    *mount = it->second;
    return true;
  }
  try {
    *mount = tf_buffer_->lookupTransform(params_.base_frame_id, laser_frame, stamp).transform;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: no transform from laser frame '%s' to '%s': %s",
                      laser_frame.c_str(), params_.base_frame_id.c_str(), e.what());
    return false;
  }
  laser_mounts_[laser_frame] = *mount;
  return true;
}

bool LocalizerNode::lookupOdomPose(const ros::Time& stamp, Pose2* odom_pose, std::string* error) {
  try {
    *odom_pose = ToPose2(
        tf_buffer_->lookupTransform(params_.odom_frame_id, params_.base_frame_id, stamp).transform);
  } catch (const tf2::TransformException& e) {
    *error = e.what();
    return false;
  }
  return true;
}

void LocalizerNode::scanDropped(const sensor_msgs::LaserScanConstPtr& msg, const std::string& why) {
  ROS_WARN_THROTTLE(5.0,
                    "tag_amcl: dropped scan in frame '%s' at %.3f: no transform to '%s' at its stamp "
                    "(%s); is odometry (tf %s -> %s) being published?",
                    msg->header.frame_id.c_str(), msg->header.stamp.toSec(),
                    params_.odom_frame_id.c_str(), why.c_str(), params_.odom_frame_id.c_str(),
                    params_.base_frame_id.c_str());
}

void LocalizerNode::scanReceived(const sensor_msgs::LaserScanConstPtr& msg) {
  last_scan_received_ = ros::Time::now();
  if (!localizer_) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: no map yet; scans are ignored");
    return;
  }
  const ros::Time now = ros::Time::now();
  const std::string problem = LaserScanProblem(*msg);
  if (!problem.empty()) {
    if (scan_problems_.shouldLog(problem)) {
      ROS_WARN("tag_amcl: ignoring a malformed scan in frame '%s': %s", msg->header.frame_id.c_str(), problem.c_str());
    }
    return;
  }
  // A scan from far ahead of the clock must never become the reference that
  // later scans are compared with. Right after time jumped back, scans still
  // in flight from the old timeline are ahead too: expected, not worth a word.
  const std::string stamp_problem = StampProblem(msg->header.stamp, now, kMaxStampAheadOfClock);
  if (!stamp_problem.empty()) {
    if ((ros::WallTime::now() - last_time_jump_).toSec() >= 5.0) {
      ROS_WARN_THROTTLE(5.0, "tag_amcl: ignoring a scan in frame '%s': %s", msg->header.frame_id.c_str(),
                        stamp_problem.c_str());
    }
    return;
  }
  // Stale: much older than the last scan processed. Refused before it can
  // wait in the queue for odometry tf no longer holds, blocking newer scans.
  if (scan_driver_->isStale(msg->header.stamp.toSec())) {
    warnStaleScan(msg->header.stamp);
    return;
  }
  const std::string intensities = IntensitiesProblem(*msg);
  if (!intensities.empty()) {
    ROS_WARN_THROTTLE(30.0, "tag_amcl: scan in frame '%s': %s", msg->header.frame_id.c_str(), intensities.c_str());
  }
  scan_queue_->push(msg, now);
  processPendingScans();
}

void LocalizerNode::pollPendingScans(const ros::SteadyTimerEvent&) {
  processPendingScans();
  // Idle until a scan waits again. Stopped here, at the poll's rate, not
  // each time tf releases the queue: starting and stopping a roscpp timer
  // wakes its thread, twice a scan otherwise.
  if (scan_queue_->empty()) {
    scan_poll_timer_.stop();
    scan_poll_running_ = false;
  }
}

void LocalizerNode::processPendingScans() {
  scan_queue_->process(
      *tf_buffer_, ros::Time::now(), [this](const sensor_msgs::LaserScanConstPtr& scan) { processScan(scan); },
      [this](const sensor_msgs::LaserScanConstPtr& scan, const std::string& why) { scanDropped(scan, why); });
  if (!scan_queue_->empty() && !scan_poll_running_) {
    scan_poll_timer_.start();
    scan_poll_running_ = true;
  }
}

void LocalizerNode::warnStaleScan(const ros::Time& stamp) const {
  ROS_WARN_THROTTLE(5.0, "tag_amcl: ignoring a scan stamped %.3f, older than the previous one (%.3f)",
                    stamp.toSec(), scan_driver_->newestStamp());
}

void LocalizerNode::processScan(const sensor_msgs::LaserScanConstPtr& msg) {
  const ros::Time stamp = msg->header.stamp;
  geometry_msgs::Transform mount;
  if (!laserMount(msg->header.frame_id, stamp, &mount)) return;
  LaserScan scan;
  if (!ToCoreScan(*msg, mount, params_.laser_angle_increment_override, &scan)) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: laser frame '%s' is tilted out of the ground plane; scans ignored",
                      msg->header.frame_id.c_str());
    return;
  }
  const DrivenScan driven = scan_driver_->process(
      localizer_.get(), scan,
      [&](double offset, Pose2* odom_pose, std::string* error) {
        return lookupOdomPose(stamp + ros::Duration(offset), odom_pose, error);
      },
      [&](const Pose2& odom_pose) {
        if (resume_pending_) resumeFromSavedPose(stamp, odom_pose);
        if (pending_seed_) submitPendingSeed();
      });
  if (driven.outcome == ScanOutcome::kStale) {
    warnStaleScan(stamp);
    return;
  }
  if (driven.outcome == ScanOutcome::kNoOdometry) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: no odometry (%s -> %s) at the scan's stamp: %s",
                      params_.odom_frame_id.c_str(), params_.base_frame_id.c_str(), driven.error.c_str());
    return;
  }
  const Pose2& odom_pose = driven.odom_pose;
  const ScanUpdate& update = driven.update;
  if (update.seed_applied) reportSeedOutcome(update);
  if (update.filter_updated) {
    last_consistency_ = update.consistency;
    last_scored_beams_ = update.used_beams;
  }
  if (update.expanded) {
    ROS_INFO("tag_amcl: %s (%zu particles)", localizer_->transitionReason().c_str(), localizer_->particles().size());
  }
  if (update.fell_back_to_global) {
    ROS_WARN("tag_amcl: %s (%zu particles)", localizer_->transitionReason().c_str(),
             localizer_->particles().size());
  }
  if ((update.filter_updated && update.used_beams == 0) || !HasUsableRange(*msg)) {
    ROS_WARN_THROTTLE(5.0,
                      "tag_amcl: scan at %.3f has no usable range (%zu readings, all NaN, inf or "
                      "outside [%.2f, %.2f] m); odometry only",
                      stamp.toSec(), msg->ranges.size(), msg->range_min, msg->range_max);
  }
  if (update.filter_updated && localizer_->hasEstimate()) {
    publishEstimate(stamp, true);
    savePoseIfDue(stamp, odom_pose);
    // Only while someone looks: no cost otherwise.
    if (scan_fit_publisher_.getNumSubscribers() > 0) {
      scan_fit_publisher_.publish(ScanFitCloud(scan, localizer_->estimate(), localizer_->likelihoodField(),
                                               params_.global_frame_id, stamp));
    }
  }
  if (localizer_->hasEstimate()) publishMapToOdom(stamp);
  // Also when seed_wanted turns: a tag localizer at its tracking rate waits for it.
  if (update.filter_updated || localizer_->state() != last_state_ || localizer_->wantsSeed() != last_seed_wanted_) {
    publishStatus(stamp);
  }
}

void LocalizerNode::publishEstimate(const ros::Time& stamp, bool particles_changed) {
  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header.stamp = stamp;
  pose.header.frame_id = params_.global_frame_id;
  pose.pose.pose = ToPoseMsg(localizer_->estimate());
  pose.pose.covariance = ToCovariance6(localizer_->covariance());
  pose_publisher_.publish(pose);

  const ros::WallTime now = ros::WallTime::now();
  if (particles_changed && (params_.gui_publish_rate <= 0.0 ||
                            (now - last_particle_publish_).toSec() >= 1.0 / params_.gui_publish_rate)) {
    last_particle_publish_ = now;
    geometry_msgs::PoseArray cloud;
    cloud.header = pose.header;
    const ParticleSet& particles = localizer_->particles();
    cloud.poses.resize(particles.size());
    for (size_t i = 0; i < particles.size(); ++i) cloud.poses[i] = ToPoseMsg(particles.pose(i));
    particle_publisher_.publish(cloud);
  }
}

void LocalizerNode::publishMapToOdom(const ros::Time& stamp) {
  if (!params_.tf_broadcast) return;
  geometry_msgs::TransformStamped tf;
  tf.header.frame_id = params_.global_frame_id;
  tf.child_frame_id = params_.odom_frame_id;
  tf.transform = ToTransformMsg(localizer_->mapToOdom());
  // At the scan's stamp and post-dated (map_to_odom_stamps.h), in one message.
  std::vector<geometry_msgs::TransformStamped> transforms;
  for (const ros::Time& at : map_to_odom_stamps_.next(stamp)) {
    tf.header.stamp = at;
    transforms.push_back(tf);
  }
  if (!transforms.empty()) tf_broadcaster_.sendTransform(transforms);
}

void LocalizerNode::publishStatus(const ros::Time& stamp) {
  if (!localizer_) return;
  const LocalizationState state = localizer_->state();
  if (state != last_state_) {
    if (state == LocalizationState::kKidnapped) {
      ROS_WARN("tag_amcl: state %s -> %s: %s", ToString(last_state_).c_str(), ToString(state).c_str(),
               localizer_->transitionReason().c_str());
    } else {
      ROS_INFO("tag_amcl: state %s -> %s: %s", ToString(last_state_).c_str(), ToString(state).c_str(),
               localizer_->transitionReason().c_str());
    }
    last_state_ = state;
    if (state == LocalizationState::kKidnapped || state == LocalizationState::kGlobal) {
      forgetSavedPose(ToString(state));
    }
  }
  tag_amcl::LocalizationStatus status;
  status.header.stamp = stamp;
  status.header.frame_id = params_.global_frame_id;
  status.state = static_cast<uint8_t>(state);
  status.state_name = ToString(state);
  status.particle_count = static_cast<uint32_t>(localizer_->particles().size());
  if (!localizer_->particles().empty()) {
    const ParticleSpread spread = localizer_->spread();
    status.sigma_x = spread.sigma_x;
    status.sigma_y = spread.sigma_y;
    status.sigma_yaw = spread.sigma_yaw;
  }
  status.w_slow = localizer_->wSlow();
  status.w_fast = localizer_->wFast();
  status.last_seed_age = last_seed_stamp_.isZero() ? -1.0 : std::max(0.0, SecondsAfter(stamp, last_seed_stamp_));
  status.update_count = localizer_->updateCount();
  status.seed_wanted = last_seed_wanted_ = localizer_->wantsSeed();
  status.reason = localizer_->transitionReason();
  status.scan_fit = last_consistency_.fitFraction();
  status.scan_conflict = last_consistency_.conflict();
  status.scan_support = last_consistency_.support();
  status.scored_beams = static_cast<uint32_t>(std::max(last_scored_beams_, 0));
  status.recovery_active = localizer_->recovery().active();
  status.inconsistent_seeds = static_cast<uint32_t>(localizer_->inconsistentSeedsInRow());
  const CameraTimeOffsetEstimator& offset = localizer_->cameraTimeOffsetEstimator();
  status.camera_time_offset = localizer_->cameraTimeOffset();
  status.camera_time_offset_estimated = offset.reporting();
  status.camera_time_offset_estimate = offset.reporting() ? offset.offset() : 0.0;
  status.camera_time_offset_sigma = offset.reporting() ? offset.offsetSigma() : -1.0;
  status.camera_time_offset_samples = static_cast<uint32_t>(offset.samples());
  status_publisher_.publish(status);
}

void LocalizerNode::savePoseIfDue(const ros::Time& stamp, const Pose2& odom_pose) {
  if (!pose_saver_ || localizer_->state() != LocalizationState::kTracking) return;
  const ros::WallTime now = ros::WallTime::now();
  if (pose_saved_ && (now - last_pose_save_).toSec() < 1.0 / params_.save_pose_rate) return;
  last_pose_save_ = now;
  pose_saved_ = true;
  SavedPose saved;
  saved.pose = localizer_->estimate();
  saved.covariance = localizer_->covariance();
  saved.odom = odom_pose;
  saved.stamp = stamp.toSec();
  pose_saver_->save(saved);
}

std::unique_ptr<PoseSaver> LocalizerNode::makePoseSaver() const {
  return std::make_unique<PoseSaver>(private_nh_, params_.has_initial_pose ? std::optional<Pose2>(params_.initial_pose)
                                                                            : std::nullopt);
}

void LocalizerNode::forgetSavedPose(const std::string& why) {
  // A restart must not resume from a pose the node itself no longer believes.
  if (!pose_saver_ || !pose_saved_) return;
  pose_saved_ = false;
  pose_saver_->forget();
  ROS_INFO("tag_amcl: %s: the saved pose is removed from the parameter server (a restart waits for a pose)",
           why.c_str());
}

void LocalizerNode::resumeFromSavedPose(const ros::Time& stamp, const Pose2& odom_pose) {
  resume_pending_ = false;
  const SavedPose saved = saved_record_->saved;
  const Pose2 moved = Between(saved.odom, odom_pose);
  const double elapsed = stamp.toSec() - saved.stamp;
  const double distance = std::hypot(moved.x, moved.y);
  // Time that went back is another run (a bag, a simulator); odometry that
  // moved further than the robot can is another odometry (its driver
  // restarted): the saved pose says nothing about where the robot is now.
  if (!(elapsed >= 0.0) || distance > kMaxResumeSpeed * elapsed + kResumeSlack) {
    ROS_INFO("tag_amcl: the saved pose is from another run (%.1f s and %.2f m of odometry since it was saved): "
             "not used",
             elapsed, distance);
    forgetSavedPose("saved by another run");
    params_.has_initial_pose = false;  // nor by a later reset or map
    saved_record_.reset();
    if (params_.global_localization_on_start && localizer_->globalLocalization()) {
      ROS_INFO("tag_amcl: global localization on start");
    } else {
      logWaitingForPose();
    }
    return;
  }
  const Pose2 carried = saved.pose * moved;
  localizer_->setPose(carried, saved.covariance);
  ROS_INFO("tag_amcl: resumed from the pose saved %.1f s ago, carried %.2f m by odometry to (%.3f, %.3f, %.3f)",
           elapsed, distance, carried.x, carried.y, carried.yaw);
}

void LocalizerNode::initialPoseReceived(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
  applyInitialPose(*msg, initial_pose_subscriber_.getTopic());
}

bool LocalizerNode::applyInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg, const std::string& source) {
  const std::string frame = StripSlash(msg.header.frame_id);
  if (frame.empty()) {
    ROS_WARN("tag_amcl: initial pose from %s has an empty frame_id; assuming '%s'", source.c_str(),
             params_.global_frame_id.c_str());
  } else if (frame != params_.global_frame_id) {
    ROS_WARN("tag_amcl: ignoring initial pose from %s in frame '%s'; initial poses must be in the global "
             "frame '%s'",
             source.c_str(), frame.c_str(), params_.global_frame_id.c_str());
    return false;
  }
  if (!localizer_) {
    ROS_WARN("tag_amcl: ignoring initial pose from %s: no map yet", source.c_str());
    return false;
  }
  Pose2 pose = ToPose2(msg.pose.pose);
  const Eigen::Matrix3d covariance = ToCovariance3(msg.pose.covariance);
  if (!pose.isFinite() || !covariance.allFinite() || covariance.diagonal().minCoeff() < 0.0) {
    ROS_WARN("tag_amcl: ignoring initial pose from %s with non-finite values or negative variances",
             source.c_str());
    return false;
  }
  // The pose is for its stamp; the robot may have moved since. Carry it
  // forward by the odometry between then and now (amcl does the same).
  if (!msg.header.stamp.isZero()) {
    const std::string stamp_problem = StampProblem(msg.header.stamp, ros::Time::now(), kMaxStampAheadOfClock);
    if (!stamp_problem.empty()) {
      ROS_WARN("tag_amcl: ignoring initial pose from %s: %s (stamp 0 means now)", source.c_str(),
               stamp_problem.c_str());
      return false;
    }
    try {
      const geometry_msgs::TransformStamped motion = tf_buffer_->lookupTransform(
          params_.base_frame_id, msg.header.stamp, params_.base_frame_id, ros::Time(0),
          params_.odom_frame_id, ros::Duration(0.5));
      // motion: base at the latest time expressed in base at the pose's stamp.
      pose = pose * ToPose2(motion.transform);
    } catch (const tf2::TransformException& e) {
      ROS_WARN("tag_amcl: could not move the initial pose from its stamp to now (%s); using it as given",
               e.what());
    }
  }
  localizer_->setPose(pose, covariance);
  resume_pending_ = false;  // a pose given now beats one saved before
  ROS_INFO("tag_amcl: initial pose (%.3f, %.3f, %.3f) received from %s", pose.x, pose.y, pose.yaw,
           source.c_str());
  publishStatus(ros::Time::now());
  return true;
}

bool LocalizerNode::globalLocalizationService(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  if (!localizer_) {
    ROS_WARN("tag_amcl: global localization requested but there is no map yet");
    return false;
  }
  if (!localizer_->globalLocalization()) {
    ROS_ERROR("tag_amcl: global localization impossible: the map has no free cell");
    return false;
  }
  ROS_INFO("tag_amcl: global localization: %zu particles over the free space",
           localizer_->particles().size());
  publishStatus(ros::Time::now());
  return true;
}

bool LocalizerNode::noMotionUpdateService(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  if (localizer_) localizer_->requestNoMotionUpdate();
  ROS_INFO("tag_amcl: the next scan updates the filter without motion");
  return true;
}

void LocalizerNode::tagSeedReceived(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
  if (!localizer_) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: ignoring tag seed: no map yet");
    return;
  }
  if (StripSlash(msg->header.frame_id) != params_.global_frame_id) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: ignoring tag seed in frame '%s'; seeds must be in '%s'",
                      msg->header.frame_id.c_str(), params_.global_frame_id.c_str());
    return;
  }
  const Pose2 pose = ToPose2(msg->pose.pose);
  const Eigen::Matrix3d covariance = ToCovariance3(msg->pose.covariance);
  if (!pose.isFinite() || !covariance.allFinite() || covariance.diagonal().minCoeff() < 0.0) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: ignoring tag seed with non-finite values or negative variances");
    return;
  }
  const std::string stamp_problem = StampProblem(msg->header.stamp, ros::Time::now(), kMaxStampAheadOfClock);
  if (!stamp_problem.empty()) {
    ROS_WARN_THROTTLE(5.0, "tag_amcl: ignoring tag seed: %s", stamp_problem.c_str());
    return;
  }
  ++seeds_received_;
  pending_seed_ = msg;  // a newer seed replaces one still waiting
  submitPendingSeed();
}

bool LocalizerNode::submitPendingSeed() {
  const ros::Time stamp = pending_seed_->header.stamp;
  TagSeed seed;
  std::string error;
  // The exposure time: image stamp + camera_time_offset (or its estimate).
  seed.applied_time_offset = localizer_->cameraTimeOffset();
  const ros::Time exposure = stamp + ros::Duration(seed.applied_time_offset);
  if (!lookupOdomPose(exposure, &seed.odom_at_stamp, &error)) {
    // Odometry at the image stamp may not have arrived yet: retry with the
    // next scan, unless the seed is older than anything tf still holds.
    if (SecondsAfter(ros::Time::now(), stamp) > params_.scan_tf_timeout) {
      ROS_WARN("tag_amcl: dropped the tag seed stamped %.3f: no odometry (%s -> %s) at its stamp: %s",
               stamp.toSec(), params_.odom_frame_id.c_str(), params_.base_frame_id.c_str(),
               error.c_str());
      pending_seed_.reset();
    }
    return false;
  }
  // The motion over the window up to the exposure, from odometry (its speed
  // and yaw rate turn the stamp's uncertainty into pose uncertainty).
  Pose2 before;
  std::string unused;
  if (lookupOdomPose(exposure - ros::Duration(kSeedMotionWindow), &before, &unused)) {
    SetSeedMotion(before, seed.odom_at_stamp, kSeedMotionWindow, &seed);
  }
  seed.base_in_map = ToPose2(pending_seed_->pose.pose);
  seed.covariance = ToCovariance3(pending_seed_->pose.covariance);
  localizer_->submitTagSeed(seed);
  last_seed_stamp_ = stamp;
  pending_seed_.reset();
  return true;
}

void LocalizerNode::reportSeedOutcome(const ScanUpdate& update) {
  switch (update.seed_outcome) {
    case SeedOutcome::kSeeded: {
      const Pose2& p = localizer_->estimate();
      ROS_INFO("tag_amcl: seeded from tags: %d particles drawn around (%.3f, %.3f, %.3f), %zu "
               "after the first update",
               params_.localizer.seeding.seed_particles, p.x, p.y, p.yaw,
               localizer_->particles().size());
      break;
    }
    case SeedOutcome::kInconsistent:
      ROS_WARN_THROTTLE(2.0,
                        "tag_amcl: tag seed disagrees with the estimate (squared Mahalanobis "
                        "distance %.1f > seed_consistency_chi2 %.1f; %d in a row)",
                        update.seed_mahalanobis2, params_.localizer.seeding.seed_consistency_chi2,
                        localizer_->inconsistentSeedsInRow());
      break;
    case SeedOutcome::kConsistent:
      ROS_DEBUG("tag_amcl: tag seed consistent (squared Mahalanobis distance %.2f)",
                update.seed_mahalanobis2);
      break;
    case SeedOutcome::kIgnored:
      ROS_WARN_THROTTLE(5.0, "tag_amcl: tag seed ignored (not finite)");
      break;
  }
}

bool LocalizerNode::reseedService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (!localizer_) {
    res.success = false;
    res.message = "no map yet";
    return true;
  }
  if (!params_.localizer.seeding.use_tag_seeds) {
    res.success = false;
    res.message = "use_tag_seeds is false: tag seeds are not subscribed";
    return true;
  }
  localizer_->requestReseed();
  publishStatus(ros::Time::now());  // seed_wanted: a tag localizer at a low rate goes to full rate
  res.success = true;
  res.message = "the next tag seed replaces the particle set";
  ROS_INFO("tag_amcl: %s", res.message.c_str());
  return true;
}

void LocalizerNode::watchClock(const ros::SteadyTimerEvent&) {
  const ros::Time now = ros::Time::now();
  // A bag restarted with --clock (or a simulator reset) sends time backwards:
  // every cached transform and the filter's odometry anchor become invalid.
  if (!last_clock_.isZero() && now + ros::Duration(1.0) < last_clock_) resetAfterTimeJump();
  last_clock_ = now;
  diagnostics_.update();
}

void LocalizerNode::resetAfterTimeJump() {
  ROS_WARN("tag_amcl: time jumped backwards (%.3f -> %.3f): clearing tf and restarting the filter",
           last_clock_.toSec(), ros::Time::now().toSec());
  last_time_jump_ = ros::WallTime::now();
  tf_buffer_->clear();
  map_to_odom_stamps_.clear();
  scan_queue_->clear();
  laser_mounts_.clear();
  scan_driver_->resetStamps();
  last_seed_stamp_ = ros::Time();
  pending_seed_.reset();
  if (localizer_) {
    localizer_->reset();
    applyStartupPose();
  }
  // The updater schedules by ROS time, which just went back: without this,
  // /diagnostics stays silent until time catches up.
  diagnostics_.force_update();
}

void LocalizerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  if (!localizer_) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no map");
    return;
  }
  const LocalizationState state = localizer_->state();
  status.add("state", ToString(state));
  status.add("particles", localizer_->particles().size());
  status.add("scans processed", scan_driver_->scansProcessed());
  status.add("filter updates", localizer_->updateCount());
  if (localizer_->particles().empty()) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, ToString(state));
    return;
  }
  const ParticleSpread spread = localizer_->spread();
  status.add("sigma x (m)", spread.sigma_x);
  status.add("sigma y (m)", spread.sigma_y);
  status.add("sigma yaw (rad)", spread.sigma_yaw);
  if (state == LocalizationState::kTracking &&
      std::max(spread.sigma_x, spread.sigma_y) <= params_.diagnostics_sigma_xy_warn) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, ToString(state));
  }
}

}  // namespace tag_amcl
