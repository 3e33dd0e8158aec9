// Scenario YAML (tag_amcl_sim_run / sim_bag / sim_node --scenario):
// LoadScenario. The file sits in <scratch>/scenarios/ with the repository's
// maps/ and config/ beside it, so that the seeds' relative paths resolve.
#include <filesystem>

#include "fuzz_support.h"
#include "tag_amcl/sim/scenario_loader.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_scenario) {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    const std::string d = fuzz::ScratchDir() + "/scenarios";
    fs::create_directories(d);
    for (const char* link : {"maps", "config"}) {
      std::error_code ignored;
      fs::create_directory_symlink(fuzz::RepoPath(link), fuzz::ScratchDir() + "/" + link, ignored);
    }
    return d;
  }();
  (void)dir;
  const std::string path = fuzz::WriteScratchFile("scenarios/s.yaml", data, size);
  try {
    const Scenario scenario = LoadScenario(path);
    fuzz::Reached("loaded");
    (void)scenario.makePath();
  } catch (const ScenarioError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
