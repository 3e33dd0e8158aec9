#include "tag_amcl/sim/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/map/map_loader.h"

namespace tag_amcl {
namespace {

std::string Join(const std::vector<std::string>& lines, const std::string& file) {
  std::string out = "scenario " + file + ":";
  for (const std::string& l : lines) out += "\n  " + l;
  return out;
}

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string Resolve(const std::string& base, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  return base + "/" + path;
}

// A mapping node whose keys are checked off as they are read; finish()
// reports the ones nobody asked for.
class Reader {
 public:
  Reader(const YAML::Node& node, const std::string& path, std::vector<std::string>* errors)
      : node_(node), path_(path), errors_(errors) {
    if (node_ && !node_.IsMap()) error("", "must be a mapping of keys");
  }

  bool has(const std::string& key) {
    used_.insert(key);
    return node_ && node_.IsMap() && get(key);
  }
  YAML::Node raw(const std::string& key) {
    used_.insert(key);
    return node_ && node_.IsMap() ? get(key) : YAML::Node();
  }
  // Const lookup: operator[] on a non-const node would add the key.
  YAML::Node get(const std::string& key) const {
    const YAML::Node& n = node_;
    return n[key];
  }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  void error(const std::string& k, const std::string& what) {
    errors_->push_back((k.empty() ? (path_.empty() ? std::string("top level") : path_) : key(k)) + " " + what);
  }

  // A finite number; with `angle` also "<degrees>deg" (common/angles.h).
  static bool ParseNumber(const YAML::Node& n, bool angle, double* out) {
    if (!n || !n.IsScalar()) return false;
    double v = 0.0;
    // ParseAngle reads a plain number too; only an angle may say "deg".
    if (!ParseAngle(n.Scalar(), &v) || (!angle && ParseDegrees(n.Scalar(), &v)) || !std::isfinite(v)) return false;
    *out = v;
    return true;
  }

  void num(const std::string& k, double* out) { scalar(k, out, false); }
  void angle(const std::string& k, double* out) { scalar(k, out, true); }
  void num(const std::string& k, float* out) {
    double v = *out;
    scalar(k, &v, false);
    *out = static_cast<float>(v);
  }
  void integer(const std::string& k, int* out) {
    if (!has(k)) return;
    try {
      *out = get(k).as<int>();
    } catch (const YAML::Exception&) {
      error(k, "must be an integer");
    }
  }
  void seed(const std::string& k, uint64_t* out) {
    if (!has(k)) return;
    try {
      *out = get(k).as<uint64_t>();
    } catch (const YAML::Exception&) {
      error(k, "must be a non-negative integer");
    }
  }
  void boolean(const std::string& k, bool* out) {
    if (!has(k)) return;
    try {
      *out = get(k).as<bool>();
    } catch (const YAML::Exception&) {
      error(k, "must be true or false");
    }
  }
  void str(const std::string& k, std::string* out) {
    if (!has(k)) return;
    if (!get(k).IsScalar()) {
      error(k, "must be a string");
      return;
    }
    *out = get(k).Scalar();
  }
  // A list of exactly n numbers (angles where `angles` says so).
  bool list(const std::string& k, size_t n, double* out, const std::vector<bool>& angles = {}) {
    if (!has(k)) return false;
    return ListOf(get(k), n, out, angles, key(k), errors_);
  }
  static bool ListOf(const YAML::Node& n, size_t count, double* out, const std::vector<bool>& angles,
                     const std::string& name, std::vector<std::string>* errors) {
    if (!n.IsSequence() || n.size() != count) {
      errors->push_back(name + " must be a list of " + std::to_string(count) + " numbers");
      return false;
    }
    for (size_t i = 0; i < count; ++i) {
      const bool is_angle = i < angles.size() && angles[i];
      if (!ParseNumber(n[i], is_angle, &out[i])) {
        errors->push_back(name + "[" + std::to_string(i) + "] must be a number" +
                          (is_angle ? " (radians, or e.g. \"90deg\")" : ""));
        return false;
      }
    }
    return true;
  }
  void color(const std::string& k, Rgb* out) {
    double c[3];
    if (list(k, 3, c)) *out = Rgb(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
  }
  // {xyz: [x, y, z], rpy: [roll, pitch, yaw]}
  void mount(const std::string& k, Pose3* out) {
    if (!has(k)) return;
    Reader m(get(k), key(k), errors_);
    double xyz[3] = {out->x, out->y, out->z}, rpy[3] = {out->roll, out->pitch, out->yaw};
    if (m.list("xyz", 3, xyz)) {
      out->x = xyz[0];
      out->y = xyz[1];
      out->z = xyz[2];
    }
    if (m.list("rpy", 3, rpy, {true, true, true})) {
      out->roll = rpy[0];
      out->pitch = rpy[1];
      out->yaw = rpy[2];
    }
    m.finish();
  }
  Reader child(const std::string& k) { return Reader(raw(k), key(k), errors_); }

  void finish() {
    if (!node_ || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>("");
      if (!used_.count(k)) error(k, "is not a known key");
    }
  }

 private:
  void scalar(const std::string& k, double* out, bool is_angle) {
    if (!has(k)) return;
    if (!ParseNumber(get(k), is_angle, out)) {
      error(k, is_angle ? "must be a number (radians, or e.g. \"90deg\")" : "must be a number");
    }
  }

  YAML::Node node_;
  std::string path_;
  std::vector<std::string>* errors_;
  std::set<std::string> used_;
};

// Calls fn(item_reader, index) for every mapping in the list at `key`.
template <typename Fn>
void ForEach(Reader& parent, const std::string& key, std::vector<std::string>* errors, Fn&& fn) {
  if (!parent.has(key)) return;
  const YAML::Node list = parent.raw(key);
  if (!list.IsSequence()) {
    parent.error(key, "must be a list");
    return;
  }
  for (size_t k = 0; k < list.size(); ++k) {
    Reader item(list[k], parent.key(key) + "[" + std::to_string(k) + "]", errors);
    fn(item, k);
    item.finish();
  }
}

void ReadWorld(Reader& r, const std::string& base, std::vector<std::string>* errors, WorldParams* w) {
  std::string map;
  r.str("map", &map);
  w->map_yaml = Resolve(base, map);
  r.num("wall_height", &w->wall_height);
  r.color("wall_color", &w->wall_color);
  r.color("floor_color", &w->floor_color);
  r.color("ceiling_color", &w->ceiling_color);
  r.color("background_color", &w->background_color);
  if (r.has("lighting")) {
    Reader l = r.child("lighting");
    l.angle("azimuth", &w->lighting.azimuth);
    l.angle("elevation", &w->lighting.elevation);
    l.num("ambient", &w->lighting.ambient);
    l.num("diffuse", &w->lighting.diffuse);
    l.num("attenuation_distance", &w->lighting.attenuation_distance);
    l.finish();
  }
  ForEach(r, "regions", errors, [&](Reader& e, size_t) {
    WorldRegionParams region;
    e.str("name", &region.name);
    double x[2] = {0, 0}, y[2] = {0, 0};
    if (!e.list("x", 2, x)) e.error("x", "is required: [x_min, x_max]");
    if (!e.list("y", 2, y)) e.error("y", "is required: [y_min, y_max]");
    region.x_min = x[0];
    region.x_max = x[1];
    region.y_min = y[0];
    region.y_max = y[1];
    e.num("height", &region.height);
    e.color("color", &region.color);
    e.num("paint_height", &region.paint_height);
    w->regions.push_back(region);
  });
  ForEach(r, "stations", errors, [&](Reader& e, size_t) {
    StationParams st;
    e.str("name", &st.name);
    double c[2] = {0, 0}, size[2] = {st.length, st.depth};
    if (!e.list("center", 2, c)) e.error("center", "is required: [x, y]");
    st.center_x = c[0];
    st.center_y = c[1];
    if (e.list("size", 2, size)) {
      st.length = size[0];
      st.depth = size[1];
    }
    e.angle("front_yaw", &st.front_yaw);
    e.num("height", &st.height);
    e.color("color", &st.color);
    if (e.has("tags")) {
      Reader t = e.child("tags");
      double ids[2] = {0, 1};
      if (t.list("ids", 2, ids)) {
        st.tag_ids = {{static_cast<int>(ids[0]), static_cast<int>(ids[1])}};
        if (ids[0] != std::floor(ids[0]) || ids[1] != std::floor(ids[1])) t.error("ids", "must be integers");
      } else {
        t.error("ids", "is required: [left_id, right_id]");
      }
      t.str("family", &st.tag_family);
      t.num("size", &st.tag_size);
      t.num("spacing", &st.tag_spacing);
      t.num("center_height", &st.tag_center_height);
      t.finish();
    } else {
      e.error("tags", "is required: {ids: [left, right], size, spacing, center_height}");
    }
    w->stations.push_back(st);
  });
  ForEach(r, "tags", errors, [&](Reader& e, size_t) {
    WorldTagParams tag;
    if (!e.has("id")) e.error("id", "is required");
    e.integer("id", &tag.id);
    e.str("family", &tag.family);
    e.num("size", &tag.size);
    double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
    if (!e.list("position", 3, xyz)) e.error("position", "is required: [x, y, z]");
    e.list("rpy", 3, rpy, {true, true, true});
    tag.pose_in_map = Pose3{xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]};
    w->tags.push_back(tag);
  });
  r.finish();
}

void ReadRobot(Reader& r, std::vector<std::string>* errors, Scenario* s) {
  const bool has_waypoints = r.has("waypoints"), has_velocity = r.has("velocity");
  if (has_waypoints == has_velocity) {
    r.error("", "needs exactly one of 'waypoints' and 'velocity'");
  }
  if (has_waypoints) {
    const YAML::Node list = r.raw("waypoints");
    if (!list.IsSequence()) {
      r.error("waypoints", "must be a list of [t, x, y, yaw]");
    } else {
      for (size_t k = 0; k < list.size(); ++k) {
        double v[4];
        if (Reader::ListOf(list[k], 4, v, {false, false, false, true},
                           r.key("waypoints[" + std::to_string(k) + "]"), errors)) {
          s->waypoints.push_back({v[0], Pose2(v[1], v[2], v[3])});
        }
      }
    }
  }
  if (has_velocity) {
    s->path_is_velocity_script = true;
    Reader v = r.child("velocity");
    double start[3] = {0, 0, 0};
    if (!v.list("start", 3, start, {false, false, true})) v.error("start", "is required: [x, y, yaw]");
    s->velocity_start = Pose2(start[0], start[1], start[2]);
    if (v.has("commands")) {
      const YAML::Node list = v.raw("commands");
      if (!list.IsSequence()) {
        v.error("commands", "must be a list of [duration, vx, vy, wz]");
      } else {
        for (size_t k = 0; k < list.size(); ++k) {
          double c[4];
          if (Reader::ListOf(list[k], 4, c, {false, false, false, true},
                             v.key("commands[" + std::to_string(k) + "]"), errors)) {
            s->velocity_commands.push_back({c[0], c[1], c[2], c[3]});
          }
        }
      }
    }
    v.finish();
  }
  r.finish();
}

void ReadEvents(Reader& top, std::vector<std::string>* errors, Scenario* s) {
  ForEach(top, "events", errors, [&](Reader& e, size_t) {
    std::string type;
    e.str("type", &type);
    if (type == "kidnap") {
      KidnapEvent k;
      if (!e.has("t")) e.error("t", "is required");
      e.num("t", &k.t);
      double pose[3];
      if (e.has("pose") && e.has("path_time")) e.error("", "takes either pose or path_time, not both");
      if (e.list("pose", 3, pose, {false, false, true})) {
        k.to_pose = true;
        k.pose = Pose2(pose[0], pose[1], pose[2]);
      } else if (e.has("path_time")) {
        k.to_pose = false;
        e.num("path_time", &k.path_time);
      } else {
        e.error("", "kidnap needs pose: [x, y, yaw] or path_time");
      }
      s->kidnaps.push_back(k);
    } else if (type == "dropout") {
      DropoutEvent d;
      e.str("sensor", &d.sensor);
      if (!e.has("start") || !e.has("end")) e.error("", "dropout needs start and end");
      e.num("start", &d.start);
      e.num("end", &d.end);
      s->dropouts.push_back(d);
    } else {
      e.error("type", "'" + type + "' must be kidnap or dropout");
    }
  });
}

void ReadClutter(Reader& top, std::vector<std::string>* errors, Scenario* s) {
  if (!top.has("clutter")) return;
  Reader c = top.child("clutter");
  SceneClutterParams& p = s->clutter;
  c.integer("people", &p.people);
  c.integer("near_robot", &p.near_robot);
  double range[2];
  if (c.list("radius", 2, range)) {
    p.radius_min = range[0];
    p.radius_max = range[1];
  }
  if (c.list("speed", 2, range)) {
    p.speed_min = range[0];
    p.speed_max = range[1];
  }
  c.num("pause_max", &p.pause_max);
  c.num("near_distance", &p.near_distance);
  c.seed("seed", &p.seed);
  auto rects = [&](const char* key, std::vector<ClutterRect>* out) {
    ForEach(c, key, errors, [&](Reader& e, size_t) {
      double x[2] = {0, 0}, y[2] = {0, 0};
      if (!e.list("x", 2, x) || !e.list("y", 2, y)) e.error("", "needs x: [min, max] and y: [min, max]");
      std::string name;
      e.str("name", &name);
      out->push_back({x[0], x[1], y[0], y[1]});
    });
  };
  rects("objects", &p.objects);
  rects("cleared", &p.cleared);
  rects("filled", &p.filled);
  c.finish();
}

// An enabled camera needs its calibration file: `load` reads it; a missing
// name or an unreadable file becomes one message.
template <typename Load>
void LoadCalibration(Reader* r, const std::string& name, const char* expected, const std::string& key,
                     Load&& load, std::vector<std::string>* errors) {
  if (name.empty()) {
    r->error("calibration", std::string("is required (") + expected + ")");
    return;
  }
  try {
    load();
  } catch (const std::exception& e) {
    errors->push_back(key + ": " + e.what());
  }
}

// The keys the camera and the omnicamera share, in this order: enabled,
// rate, time_offset, calibration (resolved against `base` into
// calibration_file) and frame_id. Returns the calibration as written.
template <typename CameraParams>
std::string ReadSharedCameraKeys(Reader& c, const std::string& base, CameraParams* p) {
  c.boolean("enabled", &p->enabled);
  c.num("rate", &p->rate);
  c.num("time_offset", &p->time_offset);
  std::string calibration;
  c.str("calibration", &calibration);
  p->calibration_file = Resolve(base, calibration);
  c.str("frame_id", &p->frame_id);
  return calibration;
}

void ReadSceneParams(Reader& r, SceneRenderParams* p) {
  r.integer("edge_samples", &p->edge_samples);
  r.num("edge_threshold", &p->edge_threshold);
}

void ReadSensors(Reader& r, const std::string& base, std::vector<std::string>* errors, Scenario* s) {
  if (r.has("laser")) {
    Reader l = r.child("laser");
    LaserSimParams& p = s->laser;
    l.boolean("enabled", &s->laser_enabled);
    l.str("frame_id", &p.frame_id);
    l.mount("mount", &p.laser_in_base);
    l.num("rate", &p.rate);
    l.num("time_offset", &p.time_offset);
    l.angle("angle_min", &p.angle_min);
    l.angle("angle_increment", &p.angle_increment);
    l.integer("beams", &p.beams);
    l.num("range_min", &p.range_min);
    l.num("range_max", &p.range_max);
    l.num("range_sigma", &p.range_sigma);
    l.num("range_resolution", &p.range_resolution);
    l.num("clutter_probability", &p.clutter_probability);
    l.num("dropout_probability", &p.dropout_probability);
    l.str("no_return", &p.no_return);
    l.finish();
  }
  if (r.has("odometry")) {
    Reader o = r.child("odometry");
    OdometrySimParams& p = s->odometry;
    o.str("model", &p.model);
    o.num("rate", &p.rate);
    o.num("time_offset", &p.time_offset);
    o.str("frame_id", &p.frame_id);
    o.str("child_frame_id", &p.child_frame_id);
    o.num("wheel_radius", &p.wheel_radius);
    o.num("wheel_distance", &p.wheel_distance);
    o.list("wheel_bearings", 3, p.wheel_bearings.data(), {true, true, true});
    o.num("wheel_slip_variance", &p.wheel_slip_variance);
    o.list("wheel_scale", 3, p.wheel_scale.data());
    o.num("alpha1", &p.alpha1);
    o.num("alpha2", &p.alpha2);
    o.num("alpha3", &p.alpha3);
    o.num("alpha4", &p.alpha4);
    o.num("alpha5", &p.alpha5);
    o.num("translation_scale", &p.translation_scale);
    o.num("rotation_scale", &p.rotation_scale);
    o.num("yaw_drift_rate", &p.yaw_drift_rate);
    o.num("pose_variance_xy", &p.pose_variance_xy);
    o.num("pose_variance_yaw", &p.pose_variance_yaw);
    o.num("twist_variance_xy", &p.twist_variance_xy);
    o.num("twist_variance_yaw", &p.twist_variance_yaw);
    o.finish();
  }
  if (r.has("camera")) {
    Reader c = r.child("camera");
    CameraSimParams& p = s->camera;
    const std::string calibration = ReadSharedCameraKeys(c, base, &p);
    c.str("optical_frame_id", &p.optical_frame_id);
    c.mount("mount", &p.camera_in_base);
    c.str("encoding", &p.render.encoding);
    c.integer("tag_supersampling", &p.render.tag_supersampling);
    ReadSceneParams(c, &p.render.scene);
    c.num("tag_white", &p.render.tag_white);
    c.num("tag_black", &p.render.tag_black);
    c.num("gain", &p.render.gain);
    c.num("noise_sigma", &p.render.noise_sigma);
    c.num("occlusion_tolerance", &p.render.occlusion_tolerance);
    c.num("latency", &p.latency);
    c.num("latency_jitter", &p.latency_jitter);
    c.num("rolling_shutter", &p.rolling_shutter);
    if (c.has("motion_blur")) {
      Reader m = c.child("motion_blur");
      m.num("exposure", &p.render.motion_blur_exposure);
      m.integer("samples", &p.render.motion_blur_samples);
      m.finish();
    }
    c.finish();
    if (p.enabled) {
      LoadCalibration(&c, calibration, "a ROS camera_info YAML", "sensors.camera.calibration",
                      [&] { p.calibration = LoadCameraCalibration(p.calibration_file); }, errors);
    }
  } else {
    s->camera.enabled = false;
  }
  if (r.has("omnicam")) {
    Reader c = r.child("omnicam");
    OmniCameraSimParams& p = s->omnicam;
    const std::string calibration = ReadSharedCameraKeys(c, base, &p);
    c.mount("mount", &p.omnicam_in_base);
    c.str("encoding", &p.render.encoding);
    ReadSceneParams(c, &p.render.scene);
    c.num("gain", &p.render.gain);
    c.num("noise_sigma", &p.render.noise_sigma);
    c.finish();
    if (p.enabled) {
      LoadCalibration(&c, calibration, "an omnicamera calibration YAML", "sensors.omnicam.calibration",
                      [&] { p.calibration = LoadOmniCameraCalibration(p.calibration_file); }, errors);
    }
  } else {
    s->omnicam.enabled = false;
  }
  if (r.has("ground_truth")) {
    Reader g = r.child("ground_truth");
    g.str("frame_id", &s->ground_truth.frame_id);
    g.str("child_frame_id", &s->ground_truth.child_frame_id);
    g.num("rate", &s->ground_truth.rate);
    g.finish();
  }
  r.finish();
}

}  // namespace

ScenarioError::ScenarioError(const std::string& file, const std::vector<std::string>& problems)
    : std::runtime_error(Join(problems, file)), problems_(problems) {}

Scenario ParseScenario(const std::string& yaml_text, const std::string& base_directory,
                       const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source_name, {std::string("is not valid YAML: ") + e.what()});
  }
  if (!root.IsMap()) throw ScenarioError(source_name, {"top level must be a mapping of keys"});
  std::vector<std::string> errors;
  Scenario s;
  s.source_file = source_name;
  Reader top(root, "", &errors);
  top.str("name", &s.name);
  std::string description;
  top.str("description", &description);
  top.seed("seed", &s.seed);
  top.num("start_time", &s.start_time);
  top.num("duration", &s.duration);
  if (top.has("world")) {
    Reader w = top.child("world");
    ReadWorld(w, base_directory, &errors, &s.world);
  } else {
    errors.push_back("world is required (map, wall_height, stations, tags)");
  }
  if (top.has("robot")) {
    Reader r = top.child("robot");
    ReadRobot(r, &errors, &s);
  } else {
    errors.push_back("robot is required (waypoints or velocity)");
  }
  ReadEvents(top, &errors, &s);
  ReadClutter(top, &errors, &s);
  {
    Reader sensors = top.child("sensors");
    ReadSensors(sensors, base_directory, &errors, &s);
  }
  top.finish();
  if (errors.empty()) {
    // The map file must load (the simulator reads it again to build the world).
    try {
      LoadMapMetadata(s.world.map_yaml);
    } catch (const std::exception& e) {
      errors.push_back(std::string("world.map: ") + e.what());
    }
    const std::vector<std::string> invalid = ValidateScenario(s);
    errors.insert(errors.end(), invalid.begin(), invalid.end());
  }
  if (!errors.empty()) throw ScenarioError(source_name, errors);
  return s;
}

Scenario LoadScenario(const std::string& yaml_path) {
  std::ifstream in(yaml_path);
  if (!in) throw ScenarioError(yaml_path, {"file does not exist or cannot be read"});
  std::stringstream text;
  text << in.rdbuf();
  return ParseScenario(text.str(), DirectoryOf(yaml_path), yaml_path);
}

}  // namespace tag_amcl
