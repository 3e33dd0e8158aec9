// map_server YAML + the image it names, as tag_amcl_node's ~map_file:
// LoadMapFromYaml, then the Localizer the node builds on the map (its
// likelihood field) and global localization over it.
// Input: the YAML, "\n#FUZZ-SPLIT#\n", the image bytes (written as "image"
// next to the YAML; the seeds' YAML says `image: image`).
#include "fuzz_support.h"
#include "tag_amcl/map/map_loader.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_map_yaml) {
  const auto [yaml, image] = fuzz::SplitInput(data, size);
  fuzz::WriteScratchFile("image", image);
  const std::string path = fuzz::WriteScratchFile("map.yaml", yaml);
  std::shared_ptr<OccupancyMap> map;
  try {
    map = std::make_shared<OccupancyMap>(LoadMapFromYaml(path));
  } catch (const MapLoadError& e) {
    fuzz::Refused(e);
    return 0;  // refused with its reason: what the node does
  }
  fuzz::Reached("loaded");
  LocalizerParams params = fuzz::NodeParams().localizer;
  try {
    Localizer localizer(params, map);
    if (localizer.globalLocalization()) fuzz::Reached("global_localization");
  } catch (const std::invalid_argument& e) {
    fuzz::Refused(e);
    // a map the localizer refuses (e.g. no free cell) is reported by the node
  }
  return 0;
}
