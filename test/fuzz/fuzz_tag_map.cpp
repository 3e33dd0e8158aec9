// Tag map YAML (tag_localizer_node's ~tag_map): LoadTagMap, then the
// TagFrameLocalizer the node builds from it.
#include "fuzz_support.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_tag_map) {
  const std::string path = fuzz::WriteScratchFile("tags.yaml", data, size);
  TagMap map;
  try {
    map = LoadTagMap(path);
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    fuzz::Reached("loaded");
    TagFrameLocalizer localizer(map, fuzz::TagNodeParams().localizer, fuzz::SimpleCalibration(64, 48));
    (void)localizer;
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
