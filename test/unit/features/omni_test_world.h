#pragma once
// A small world for the omnicamera feature tests: a 6 m x 4 m room, a
// full-height pillar and a door painted on the north wall (the simulator's
// own omnicamera test world), with the azimuths at which the omnicamera can
// see the world's vertical edges.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/sim/grid_ray_caster.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/world.h"
#include "unit/sim/sim_test_worlds.h"

namespace tag_amcl {
namespace testing {

inline std::string OmniCalibrationFile() {
  return std::string(TAG_AMCL_SOURCE_DIR) + "/config/cameras/omnicam.yaml";
}

inline std::unique_ptr<World> PillarDoorWorld() {
  WorldParams p = PlainWorldParams(2.5);
  WorldRegionParams door;
  door.name = "door";
  door.x_min = 1.0;
  door.x_max = 1.9;
  door.y_min = 4.0;
  door.y_max = 4.2;
  door.color = Rgb(90, 65, 45);
  door.paint_height = 2.0;
  p.regions.push_back(door);
  return std::make_unique<World>(p, WithSolid(BoxRoomMap(0.0, 0.0, 6.0, 4.0), 4.0, 1.0, 4.4, 1.4));
}

struct VisibleEdge {
  double x, y;     // map frame
  double azimuth;  // rad, from the eye, in the eye's axes
  double range;    // m
};

// The vertical edges with a clear line of sight from the eye (x, y, yaw in the map).
inline std::vector<VisibleEdge> VisibleEdges(const World& world, const Pose2& eye) {
  const OccupancyMap& map = world.map();
  const GridRayCaster caster(map.width(), map.height(), map.resolution(), map.origin(), world.cellLabels());
  std::vector<VisibleEdge> out;
  for (const VerticalEdge& e : world.verticalEdges()) {
    const double d = std::hypot(e.x - eye.x, e.y - eye.y);
    const double a = std::atan2(e.y - eye.y, e.x - eye.x);
    bool seen = false;
    for (double side : {-1.0, 1.0}) {
      const GridRayHit h = caster.cast(eye.x, eye.y, a + side * 0.002, 30.0);
      if (h.hit && std::fabs(h.range - d) < 0.05) seen = true;
    }
    if (seen) out.push_back({e.x, e.y, NormalizeAngle(a - eye.yaw), d});
  }
  return out;
}

}  // namespace testing
}  // namespace tag_amcl
