#pragma once
// The simulated world: the occupancy map extruded to walls, with materials
// (height and paint per cell), machines ("stations") carrying a pair of
// AprilTags on their front face as in the first paper's factory (§3.2,
// Fig. 8), free-standing tags, and the lighting the renderers use.
//
// Geometry comes from the map alone: every occupied cell is a vertical prism
// from the floor to its material's height; free and unknown cells are empty.
// Regions and stations only give cells a height and a paint, so the laser,
// the cameras and the localizer's map always agree on where things are.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/map/occupancy_map.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/tags/tag_pattern.h"

namespace tag_amcl {

// RGB, each channel 0..255 (albedo times the renderer's exposure).
using Rgb = Eigen::Vector3f;

// A rectangle of the map (axis-aligned in the map frame) whose occupied
// cells get their own height and paint: a box, a pillar, a door painted on
// a wall, a machine.
struct WorldRegionParams {
  std::string name;
  double x_min = 0.0, x_max = 0.0;  // m, map frame
  double y_min = 0.0, y_max = 0.0;
  double height = -1.0;             // m of the obstacle; < 0: the wall height
  Rgb color = Rgb(150, 150, 150);
  // The paint covers the faces from the floor up to this height (a door:
  // 2.0 m); above it the wall colour. < 0: the whole height.
  double paint_height = -1.0;
};

// A machine: a footprint (already occupied in the map) with two tags side by
// side on its front face, the paper's "dual AprilTag" (§3.2: "two AprilTags
// attached to the front side of production equipment").
struct StationParams {
  std::string name;
  double center_x = 0.0, center_y = 0.0;  // m, footprint centre in the map
  double length = 1.0;  // m, along the front face
  double depth = 0.8;   // m, front to back
  double front_yaw = 0.0;  // rad, direction the front face looks (its outward normal)
  double height = 1.2;  // m
  Rgb color = Rgb(90, 110, 140);
  std::array<int, 2> tag_ids = {{0, 1}};  // left, right as seen facing the front
  std::string tag_family = "tag36h11";
  double tag_size = 0.16;        // m, detection-square edge (AprilTag's size)
  double tag_spacing = 0.5;      // m, between the two tag centres
  double tag_center_height = 0.6;  // m above the floor
};

// A tag anywhere (on a wall, on a stand). Tag frame: origin at the centre,
// z out of the printed face (towards a viewer), x to the viewer's right,
// y up the printed pattern. `pose_in_map` with roll = pitch = 0 is a tag
// standing upright whose face looks along yaw.
struct WorldTagParams {
  int id = 0;
  std::string family = "tag36h11";
  double size = 0.16;  // m, detection-square edge
  Pose3 pose_in_map;   // the normal's direction is yaw (pitch > 0 tilts it down)
  std::string station;  // filled for station tags
};

struct LightingParams {
  // One distant light plus ambient, with "wrap" shading (0.5 + 0.5 n.l) so
  // that walls of all four orientations get distinct brightness and every
  // corner shows as a vertical edge.
  double azimuth = 0.52;    // rad, direction towards the light in the map frame
  double elevation = 0.6;   // rad
  double ambient = 0.6;     // fraction of albedo lit by ambient light
  double diffuse = 0.4;     // fraction lit by the distant light
  // Brightness falls as 1 / (1 + (d / attenuation_distance)^2), d the 3D
  // distance from the camera: a near face stands out against a far face of
  // the same orientation. <= 0: no falloff.
  double attenuation_distance = 12.0;  // m
};

struct WorldParams {
  std::string map_yaml;  // map_server YAML (path as given; resolved by the loader)
  double wall_height = 2.5;  // m, also the ceiling height
  Rgb wall_color = Rgb(200, 196, 185);
  Rgb floor_color = Rgb(105, 104, 100);
  Rgb ceiling_color = Rgb(235, 235, 235);
  Rgb background_color = Rgb(20, 20, 20);  // beyond the map
  LightingParams lighting;
  std::vector<WorldRegionParams> regions;
  std::vector<StationParams> stations;
  std::vector<WorldTagParams> tags;
};

// One readable message per bad value ("world.stations[2].tag_size (-1) must be > 0").
std::vector<std::string> ValidateWorldParams(const WorldParams& params);

// What a cell is made of. Index 0 of World::materials() is the wall.
struct WorldMaterial {
  std::string name;
  double height = 2.5;
  Rgb color;          // paint below paint_height
  double paint_height = 2.5;
  Rgb color_above;    // above paint_height
};

// A tag placed in the world, with its pattern.
struct WorldTag {
  int id = 0;
  std::string family;
  double size = 0.0;  // m, detection-square edge
  Eigen::Isometry3d tag_in_map = Eigen::Isometry3d::Identity();
  std::string station;
  TagPattern pattern;

  // The detection square's corners in the map frame, in libapriltag's
  // order for an upright tag: bottom-left, bottom-right, top-right, top-left
  // as a viewer facing the tag sees them.
  std::array<Eigen::Vector3d, 4> cornersInMap() const;
};

// A vertical edge of the extruded walls: a grid vertex where the rendered
// surface changes (a corner of the geometry, or where two paints meet along a
// face). `height` is the taller side's.
struct VerticalEdge {
  double x = 0.0, y = 0.0;  // m, map frame
  double height = 0.0;
  bool is_corner = false;   // geometry corner (else a paint boundary)
};

class World {
 public:
  // Throws std::invalid_argument with every validation message, or when a
  // station's footprint is not occupied in the map or a tag sits inside an
  // occupied cell.
  World(const WorldParams& params, OccupancyMap map);

  const WorldParams& params() const { return params_; }
  const OccupancyMap& map() const { return map_; }
  const std::vector<WorldTag>& tags() const { return tags_; }
  const std::vector<WorldMaterial>& materials() const { return materials_; }
  // Per cell: 0 free (the ray passes), k >= 1 occupied with materials()[k - 1].
  const std::vector<uint8_t>& cellLabels() const { return labels_; }
  double wallHeight() const { return params_.wall_height; }

  // Labels of the cells whose obstacle reaches above height z (1) or not (0):
  // what a planar sensor at height z sees.
  std::vector<uint8_t> solidAbove(double z) const;

  // Every vertical edge (see VerticalEdge), in no particular order.
  std::vector<VerticalEdge> verticalEdges() const;

 private:
  const WorldParams params_;
  OccupancyMap map_;
  std::vector<WorldMaterial> materials_;
  std::vector<uint8_t> labels_;
  std::vector<WorldTag> tags_;
};

}  // namespace tag_amcl
