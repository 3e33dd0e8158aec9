// The bag reader of tag_amcl_offline: RunLocalizerOnBag on the bytes written
// as a .bag file (the seeds: short simulator bags, scans + tf), with the
// Localizer on the factory map, as the program runs it.
#include "fuzz_support.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/ros/bag_localization.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_bag) {
  static const auto map = std::make_shared<const OccupancyMap>(LoadMapFromYaml(fuzz::RepoPath("maps/factory.yaml")));
  BagRunOptions options;
  options.bag_path = fuzz::WriteScratchFile("run.bag", data, size);
  options.scan_topic = "/scan";
  const LocalizerNodeParams& params = fuzz::NodeParams();
  Localizer localizer(params.localizer, map);
  localizer.setPose(Pose2(1.5, 2.5, 0.0), params.initial_covariance);
  try {
    const BagRunSummary summary = RunLocalizerOnBag(options, params, &localizer, [](const ScanRecord&) {});
    if (summary.filter_updates > 0) fuzz::Reached("updated");
  } catch (const std::runtime_error&) {
    // "bag ... cannot be read: ..." and the like: one line, exit 1
  }
  return 0;
}
