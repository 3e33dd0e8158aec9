// The parameter YAML of tag_amcl_offline --params (tag_amcl_node's amcl-named
// parameters): YamlParamReader, LoadLocalizerNodeParams, and, when they are
// valid, what the program builds from them: the Localizer (on a small map;
// the file's map_file is not loaded, the map harness covers maps), its
// initial pose and two scan updates.
#include "fuzz_support.h"
#include "tag_amcl/ros/param_reader.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_offline_params) {
  const std::string path = fuzz::WriteScratchFile("params.yaml", data, size);
  LocalizerNodeParams params;
  try {
    YamlParamReader reader(path);
    if (reader.fileIsEmpty()) return 0;
    std::vector<std::string> errors;
    params = LoadLocalizerNodeParams(&reader, &errors);
    if (!errors.empty()) return 0;
    (void)reader.unusedKeys();
  } catch (const std::runtime_error&) {
    return 0;  // tag_amcl_offline: one line naming the file
  }
  LaserScan scan;
  scan.angle_min = -2.0;
  scan.angle_increment = 0.02;
  scan.range_min = 0.05;
  scan.range_max = 10.0;
  for (int k = 0; k < 200; ++k) scan.ranges.push_back(0.5f + 0.01f * (k % 50));
  try {
    Localizer localizer(params.localizer, fuzz::SmallMap());
    if (params.has_initial_pose) {
      localizer.setPose(params.initial_pose, params.initial_covariance);
    } else {
      localizer.globalLocalization();
    }
    scan.stamp = 1.0;
    (void)localizer.processScan(Pose2(), scan);
    scan.stamp = 2.0;
    if (localizer.processScan(Pose2(0.5, 0.1, 0.6), scan).filter_updated) fuzz::Reached("updated");
  } catch (const std::invalid_argument&) {
    // invalid parameters: the program prints them and exits 2
  }
  return 0;
}
