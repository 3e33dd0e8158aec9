#include "tag_amcl/sim/world.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/tags/tag_family.h"
#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
namespace {

bool ValidColor(const Rgb& c) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(c[k]) || c[k] < 0.0f || c[k] > 255.0f) return false;
  }
  return true;
}

// Rotation from the tag frame (x right, y up, z out of the face) to the map
// for a tag whose normal looks along +x before Pose3's rotation is applied.
Eigen::Matrix3d TagReferenceRotation() {
  Eigen::Matrix3d r;
  r << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return r;
}

}  // namespace

std::array<Eigen::Vector3d, 4> WorldTag::cornersInMap() const {
  const double h = size / 2.0;
  return {{tag_in_map * Eigen::Vector3d(-h, -h, 0), tag_in_map * Eigen::Vector3d(h, -h, 0),
           tag_in_map * Eigen::Vector3d(h, h, 0), tag_in_map * Eigen::Vector3d(-h, h, 0)}};
}

std::vector<std::string> ValidateWorldParams(const WorldParams& p) {
  std::vector<std::string> errors;
  auto positive = [&](const std::string& key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) errors.push_back(key + " (" + FormatNumber(v) + ") must be > 0");
  };
  if (p.map_yaml.empty()) errors.push_back("world.map is missing (a map_server YAML file)");
  positive("world.wall_height", p.wall_height);
  if (!ValidColor(p.wall_color)) errors.push_back("world.wall_color must be three numbers in 0..255");
  if (!ValidColor(p.floor_color)) errors.push_back("world.floor_color must be three numbers in 0..255");
  if (!ValidColor(p.ceiling_color)) errors.push_back("world.ceiling_color must be three numbers in 0..255");
  const LightingParams& l = p.lighting;
  if (!(l.ambient >= 0.0) || !(l.diffuse >= 0.0) || l.ambient + l.diffuse > 1.5) {
    errors.push_back("world.lighting.ambient (" + FormatNumber(l.ambient) + ") and diffuse (" +
                     FormatNumber(l.diffuse) + ") must be >= 0 with a sum <= 1.5");
  }
  for (size_t k = 0; k < p.regions.size(); ++k) {
    const WorldRegionParams& r = p.regions[k];
    const std::string key = "world.regions[" + std::to_string(k) + "]" +
                            (r.name.empty() ? "" : " (" + r.name + ")");
    if (!(r.x_max > r.x_min) || !(r.y_max > r.y_min)) {
      errors.push_back(key + " must have x_min < x_max and y_min < y_max");
    }
    if (r.height > p.wall_height) {
      errors.push_back(key + ".height (" + FormatNumber(r.height) + ") must be <= world.wall_height (" +
                       FormatNumber(p.wall_height) + ")");
    }
    if (r.height == 0.0) errors.push_back(key + ".height must be > 0 (or < 0 for the wall height)");
    if (!ValidColor(r.color)) errors.push_back(key + ".color must be three numbers in 0..255");
  }
  std::vector<int> seen_ids;
  auto check_tag = [&](const std::string& key, int id, const std::string& family, double size) {
    if (!TagFamily::IsKnown(family)) {
      errors.push_back(key + ".family '" + family + "' is not a libapriltag family");
    } else {
      const TagFamily f(family);
      if (id < 0 || id >= f.codeCount()) {
        errors.push_back(key + " id " + std::to_string(id) + " is not in " + family + " (0.." +
                         std::to_string(f.codeCount() - 1) + ")");
      }
    }
    positive(key + ".size", size);
    for (int other : seen_ids) {
      if (other == id) errors.push_back(key + " id " + std::to_string(id) + " is used twice");
    }
    seen_ids.push_back(id);
  };
  for (size_t k = 0; k < p.stations.size(); ++k) {
    const StationParams& s = p.stations[k];
    const std::string key = "world.stations[" + std::to_string(k) + "]" +
                            (s.name.empty() ? "" : " (" + s.name + ")");
    if (s.name.empty()) errors.push_back(key + ".name is missing");
    positive(key + ".length", s.length);
    positive(key + ".depth", s.depth);
    positive(key + ".height", s.height);
    if (s.height > p.wall_height) {
      errors.push_back(key + ".height (" + FormatNumber(s.height) + ") must be <= world.wall_height (" +
                       FormatNumber(p.wall_height) + ")");
    }
    if (!ValidColor(s.color)) errors.push_back(key + ".color must be three numbers in 0..255");
    check_tag(key + ".tags[0]", s.tag_ids[0], s.tag_family, s.tag_size);
    check_tag(key + ".tags[1]", s.tag_ids[1], s.tag_family, s.tag_size);
    const double printed = s.tag_size * 1.25;  // tag36h11's printed square; others are close
    if (s.tag_spacing < printed) {
      errors.push_back(key + ".tag_spacing (" + FormatNumber(s.tag_spacing) +
                       ") must leave the two printed tags apart (>= " + FormatNumber(printed) + ")");
    }
    if (s.tag_spacing + printed > s.length) {
      errors.push_back(key + ": the tags (spacing " + FormatNumber(s.tag_spacing) + " + printed size " +
                       FormatNumber(printed) + ") do not fit on the front face (length " + FormatNumber(s.length) + ")");
    }
    if (s.tag_center_height - printed / 2 < 0.0 || s.tag_center_height + printed / 2 > s.height) {
      errors.push_back(key + ".tag_center_height (" + FormatNumber(s.tag_center_height) +
                       ") puts the tags off the front face (height " + FormatNumber(s.height) + ")");
    }
  }
  for (size_t k = 0; k < p.tags.size(); ++k) {
    const WorldTagParams& t = p.tags[k];
    const std::string key = "world.tags[" + std::to_string(k) + "]";
    check_tag(key, t.id, t.family, t.size);
    if (!t.pose_in_map.isFinite()) errors.push_back(key + ".pose must be finite numbers");
  }
  return errors;
}

World::World(const WorldParams& params, OccupancyMap map) : params_(params), map_(std::move(map)) {
  std::vector<std::string> errors = ValidateWorldParams(params_);
  if (map_.empty()) errors.push_back("world.map '" + params_.map_yaml + "' has no cells");
  ThrowIfInvalid("", errors);

  const int w = map_.width(), h = map_.height();
  materials_.push_back({"wall", params_.wall_height, params_.wall_color, params_.wall_height,
                        params_.wall_color});
  labels_.assign(static_cast<size_t>(w) * h, 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      if (map_.isOccupied(i, j)) labels_[static_cast<size_t>(j) * w + i] = 1;
    }
  }
  auto add_material = [&](const WorldMaterial& m) {
    if (materials_.size() >= 255) {
      errors.push_back("world: more than 254 regions and stations");
      ThrowIfInvalid("", errors);
    }
    materials_.push_back(m);
    return static_cast<uint8_t>(materials_.size());
  };
  // Occupied cells whose centre passes `inside` get `label`; returns how many.
  auto paint_cells = [&](uint8_t label, double x0, double y0, double x1, double y1,
                         auto&& inside) {
    int count = 0;
    int i0, j0, i1, j1, ia, ja, ib, jb;
    // The map may be rotated: take the cell range of the bounding box corners.
    map_.worldToCell(x0, y0, &ia, &ja);
    map_.worldToCell(x1, y1, &ib, &jb);
    int ic, jc, id, jd;
    map_.worldToCell(x0, y1, &ic, &jc);
    map_.worldToCell(x1, y0, &id, &jd);
    i0 = std::max(0, std::min({ia, ib, ic, id}) - 1);
    i1 = std::min(w - 1, std::max({ia, ib, ic, id}) + 1);
    j0 = std::max(0, std::min({ja, jb, jc, jd}) - 1);
    j1 = std::min(h - 1, std::max({ja, jb, jc, jd}) + 1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        double cx, cy;
        map_.cellCenter(i, j, &cx, &cy);
        uint8_t& cell = labels_[static_cast<size_t>(j) * w + i];
        if (cell != 0 && inside(cx, cy)) {
          cell = label;
          ++count;
        }
      }
    }
    return count;
  };

  for (const WorldRegionParams& r : params_.regions) {
    const double height = r.height < 0.0 ? params_.wall_height : r.height;
    const double paint = r.paint_height < 0.0 ? height : std::min(r.paint_height, height);
    const uint8_t label = add_material({r.name.empty() ? "region" : r.name, height, r.color, paint,
                                        params_.wall_color});
    paint_cells(label, r.x_min, r.y_min, r.x_max, r.y_max, [&](double x, double y) {
      return x >= r.x_min && x <= r.x_max && y >= r.y_min && y <= r.y_max;
    });
  }

  const Eigen::Matrix3d reference = TagReferenceRotation();
  for (const StationParams& s : params_.stations) {
    const uint8_t label = add_material({s.name, s.height, s.color, s.height, s.color});
    const double c = std::cos(s.front_yaw), sn = std::sin(s.front_yaw);
    // Footprint frame: u along the normal (front), v along the face.
    auto inside = [&](double x, double y) {
      const double dx = x - s.center_x, dy = y - s.center_y;
      const double u = c * dx + sn * dy, v = -sn * dx + c * dy;
      return std::fabs(u) <= s.depth / 2 + 1e-9 && std::fabs(v) <= s.length / 2 + 1e-9;
    };
    const double ext = std::hypot(s.depth, s.length) / 2;
    const int painted = paint_cells(label, s.center_x - ext, s.center_y - ext, s.center_x + ext,
                                    s.center_y + ext, inside);
    // Every cell centre of the footprint must be occupied in the map.
    const double res = map_.resolution();
    int missing = 0, total = 0;
    for (double u = -s.depth / 2 + res / 2; u < s.depth / 2; u += res) {
      for (double v = -s.length / 2 + res / 2; v < s.length / 2; v += res) {
        const double x = s.center_x + c * u - sn * v, y = s.center_y + sn * u + c * v;
        int i, j;
        map_.worldToCell(x, y, &i, &j);
        ++total;
        if (!map_.inBounds(i, j) || !map_.isOccupied(i, j)) ++missing;
      }
    }
    if (painted == 0 || missing > 0) {
      errors.push_back("world.stations '" + s.name + "': " + std::to_string(missing) + " of " +
                       std::to_string(total) + " footprint cells are not occupied in the map " +
                       "(draw the machine into the map, or fix center/length/depth/front_yaw)");
    }
    // The dual tag on the front face: id[0] on the left, id[1] on the right
    // as seen by a viewer facing the machine.
    const Eigen::Vector2d normal(c, sn), right(-sn, c);
    const Eigen::Vector2d face = Eigen::Vector2d(s.center_x, s.center_y) + normal * (s.depth / 2);
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d at = face + right * ((k == 0 ? -0.5 : 0.5) * s.tag_spacing);
      WorldTag tag;
      tag.id = s.tag_ids[k];
      tag.family = s.tag_family;
      tag.size = s.tag_size;
      tag.station = s.name;
      Pose3 pose;
      pose.x = at.x();
      pose.y = at.y();
      pose.z = s.tag_center_height;
      pose.yaw = s.front_yaw;
      tag.tag_in_map = pose.toIsometry();
      tag.tag_in_map.linear() = tag.tag_in_map.linear() * reference;
      tags_.push_back(tag);
    }
  }
  for (const WorldTagParams& t : params_.tags) {
    WorldTag tag;
    tag.id = t.id;
    tag.family = t.family;
    tag.size = t.size;
    tag.station = t.station;
    tag.tag_in_map = t.pose_in_map.toIsometry();
    tag.tag_in_map.linear() = tag.tag_in_map.linear() * reference;
    tags_.push_back(tag);
  }
  // Patterns, and no tag inside an obstacle (a tag on a face that does not
  // lie on cell boundaries would be hidden by the staircase of cells).
  for (WorldTag& tag : tags_) {
    const TagFamily family(tag.family);
    tag.pattern = family.pattern(tag.id);
    const double half = tag.size * tag.pattern.printedScale() / 2;
    int buried = 0;
    for (int a = -4; a <= 4; ++a) {
      for (int b = -4; b <= 4; ++b) {
        const Eigen::Vector3d p = tag.tag_in_map * Eigen::Vector3d(half * a / 4.0 * 0.999,
                                                                     half * b / 4.0 * 0.999, 0.002);
        int i, j;
        map_.worldToCell(p.x(), p.y(), &i, &j);
        if (!map_.inBounds(i, j)) continue;
        const uint8_t l = labels_[static_cast<size_t>(j) * w + i];
        if (l != 0 && p.z() < materials_[l - 1].height) ++buried;
      }
    }
    if (buried > 0) {
      errors.push_back("world: tag " + std::to_string(tag.id) + (tag.station.empty() ? "" : " of station '" + tag.station + "'") +
                       " lies inside an occupied cell (" + std::to_string(buried) +
                       " of 81 sample points); put its face on a cell boundary");
    }
  }
  ThrowIfInvalid("", errors);
}

std::vector<uint8_t> World::solidAbove(double z) const {
  std::vector<uint8_t> out(labels_.size(), 0);
  for (size_t k = 0; k < labels_.size(); ++k) {
    if (labels_[k] != 0 && materials_[labels_[k] - 1].height > z) out[k] = 1;
  }
  return out;
}

std::vector<VerticalEdge> World::verticalEdges() const {
  std::vector<VerticalEdge> edges;
  const int w = map_.width(), h = map_.height();
  auto label = [&](int i, int j) -> uint8_t {
    return (i < 0 || j < 0 || i >= w || j >= h) ? 0 : labels_[static_cast<size_t>(j) * w + i];
  };
  auto same_look = [&](uint8_t a, uint8_t b) {
    if (a == b) return true;
    const WorldMaterial& ma = materials_[a - 1];
    const WorldMaterial& mb = materials_[b - 1];
    return ma.height == mb.height && ma.color == mb.color && ma.paint_height == mb.paint_height &&
           ma.color_above == mb.color_above;
  };
  const double res = map_.resolution();
  const Pose2& o = map_.origin();
  for (int vj = 0; vj <= h; ++vj) {
    for (int vi = 0; vi <= w; ++vi) {
      // The four cells around vertex (vi, vj): a b on the bottom, c d on top.
      const uint8_t a = label(vi - 1, vj - 1), b = label(vi, vj - 1);
      const uint8_t c = label(vi - 1, vj), d = label(vi, vj);
      const int n = (a != 0) + (b != 0) + (c != 0) + (d != 0);
      if (n == 0 || n == 4) continue;
      VerticalEdge e;
      if (n == 1 || n == 3 || (n == 2 && ((a && d) || (b && c)))) {
        e.is_corner = true;
      } else {
        // Two neighbours side by side, one free side: a straight face. An
        // edge only where their look changes.
        uint8_t p, q;
        if (a && b) { p = a; q = b; }
        else if (c && d) { p = c; q = d; }
        else if (a && c) { p = a; q = c; }
        else { p = b; q = d; }
        if (same_look(p, q)) continue;
        e.is_corner = materials_[p - 1].height != materials_[q - 1].height;
      }
      double top = 0.0;
      for (uint8_t l : {a, b, c, d}) {
        if (l) top = std::max(top, materials_[l - 1].height);
      }
      e.height = top;
      o.transformPoint(vi * res, vj * res, &e.x, &e.y);
      edges.push_back(e);
    }
  }
  return edges;
}

}  // namespace tag_amcl
