// Feature map YAML (the landmark plugin's feature_map): LoadFeatureMap.
#include "fuzz_support.h"
#include "tag_amcl/features/feature_map_io.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_feature_map) {
  const std::string path = fuzz::WriteScratchFile("features.yaml", data, size);
  try {
    const FeatureMap map = LoadFeatureMap(path);
    (void)map;
    fuzz::Reached("loaded");
  } catch (const FeatureMapError&) {
  }
  return 0;
}
