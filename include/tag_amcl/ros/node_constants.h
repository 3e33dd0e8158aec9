#pragma once
// Default topic and service names of tag_amcl_node (ROS amcl's names, then ours).

namespace tag_amcl {

constexpr char kScanTopic[] = "scan";
constexpr char kInitialPoseTopic[] = "initialpose";
constexpr char kMapTopic[] = "map";
constexpr char kMapMetadataTopic[] = "map_metadata";
constexpr char kPoseTopic[] = "amcl_pose";
constexpr char kParticleCloudTopic[] = "particlecloud";
constexpr char kStatusTopic[] = "status";  // private: ~status
constexpr char kGlobalLocalizationService[] = "global_localization";
constexpr char kNoMotionUpdateService[] = "request_nomotion_update";
constexpr char kSetMapService[] = "set_map";
constexpr char kStaticMapService[] = "static_map";  // asked when use_map_topic is false
// Ours.
constexpr char kTagSeedTopic[] = "tag_seed";
// tag_amcl_node's ~status as the tag localizer subscribes it (remappable).
constexpr char kLocalizerStatusTopic[] = "tag_amcl/status";
constexpr char kReseedService[] = "reseed_from_tags";  // private: ~reseed_from_tags
constexpr char kScanFitTopic[] = "scan_fit";  // private: ~scan_fit (PointCloud2, only while subscribed)

// Messages stamped further ahead of the clock than this are refused (s): more
// than any clock skew between a sensor's computer and ours.
constexpr double kMaxStampAheadOfClock = 1.0;
// A scan older than the last one processed by more than this (s) is stale
// (a slightly older one is harmless: odometry moves either way).
constexpr double kStaleScanAge = 1.0;

}  // namespace tag_amcl
