#include "tag_amcl/ros/bag_localization.h"

#include <ros/exception.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "tag_amcl/filter/scan_driver.h"
#include "tag_amcl/ros/message_checks.h"
#include "tag_amcl/ros/msg_conversion.h"
#include "tag_amcl/ros/node_constants.h"

namespace tag_amcl {

namespace {

// Little-endian uint32 at `in`'s position; false at the end of the file.
bool ReadU32(std::istream& in, uint32_t* v) {
  unsigned char b[4];
  if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
  *v = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  return true;
}

// Walks the records from `begin` to `end` (header length, header, data
// length, data): every length must fit in what is left. A chunk's fields
// (op 0x05) are returned through `chunks` when given; chunks inside chunks
// are not looked for.
struct ChunkFields {
  uint64_t data_begin = 0;
  uint32_t data_len = 0;
  std::string compression;
  uint64_t size = 0;
  bool has_size = false;
};

std::string WalkRecords(std::istream& in, uint64_t begin, uint64_t end, const std::string& where,
                        std::vector<ChunkFields>* chunks) {
  uint64_t pos = begin;
  while (pos < end) {
    in.clear();
    in.seekg(static_cast<std::streamoff>(pos));
    uint32_t header_len = 0;
    if (end - pos < 4 || !ReadU32(in, &header_len)) return "record at byte " + std::to_string(pos) + where + " is cut off";
    if (header_len > end - pos - 4) {
      return "record at byte " + std::to_string(pos) + where + " claims a " + std::to_string(header_len) +
             "-byte header, " + std::to_string(end - pos - 4) + " bytes are left";
    }
    std::string header(header_len, '\0');
    if (header_len > 0 && !in.read(&header[0], header_len)) return "record at byte " + std::to_string(pos) + where + " is cut off";
    ChunkFields chunk;
    bool is_chunk = false;
    for (size_t at = 0; at < header.size();) {
      if (header.size() - at < 4) return "record at byte " + std::to_string(pos) + where + " has a broken header";
      const uint32_t field_len = static_cast<unsigned char>(header[at]) | (static_cast<unsigned char>(header[at + 1]) << 8) |
                                 (static_cast<unsigned char>(header[at + 2]) << 16) |
                                 (static_cast<uint32_t>(static_cast<unsigned char>(header[at + 3])) << 24);
      at += 4;
      if (field_len > header.size() - at) return "record at byte " + std::to_string(pos) + where + " has a broken header";
      const std::string field = header.substr(at, field_len);
      at += field_len;
      const size_t eq = field.find('=');
      if (eq == std::string::npos) continue;
      const std::string name = field.substr(0, eq), value = field.substr(eq + 1);
      if (name == "op" && value.size() == 1 && value[0] == 0x05) is_chunk = true;
      if (name == "compression") chunk.compression = value;
      if (name == "size" && value.size() == 4) {
        chunk.size = static_cast<unsigned char>(value[0]) | (static_cast<unsigned char>(value[1]) << 8) |
                     (static_cast<unsigned char>(value[2]) << 16) |
                     (static_cast<uint64_t>(static_cast<unsigned char>(value[3])) << 24);
        chunk.has_size = true;
      }
    }
    uint32_t data_len = 0;
    const uint64_t left = end - pos - 4 - header_len;
    if (left < 4 || !ReadU32(in, &data_len)) return "record at byte " + std::to_string(pos) + where + " is cut off";
    if (data_len > left - 4) {
      return "record at byte " + std::to_string(pos) + where + " claims " + std::to_string(data_len) + " bytes of data, " +
             std::to_string(left - 4) + " are left";
    }
    if (is_chunk && chunks) {
      chunk.data_begin = pos + 8 + header_len;
      chunk.data_len = data_len;
      chunks->push_back(chunk);
    }
    pos += 8 + static_cast<uint64_t>(header_len) + data_len;
  }
  return "";
}

}  // namespace

// rosbag allocates whatever a record's length fields claim before it reads
// (a corrupted length of 2 GB is a 2 GB allocation), so the bag's structure is
// checked first: the top-level records, the records inside uncompressed
// chunks, and the uncompressed size a compressed chunk claims.
std::string BagStructureProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be opened";
  in.seekg(0, std::ios::end);
  const uint64_t file_size = static_cast<uint64_t>(in.tellg());
  static const std::string kMagic = "#ROSBAG V2.0\n";
  std::string magic(kMagic.size(), '\0');
  in.seekg(0);
  if (!in.read(&magic[0], static_cast<std::streamsize>(magic.size())) || magic != kMagic) {
    return "";  // not a 2.0 bag: rosbag says what it is
  }
  std::vector<ChunkFields> chunks;
  std::string problem = WalkRecords(in, kMagic.size(), file_size, "", &chunks);
  if (!problem.empty()) return problem;
  for (const ChunkFields& c : chunks) {
    const std::string where = " (in the chunk at byte " + std::to_string(c.data_begin) + ")";
    if (!c.has_size) return "chunk at byte " + std::to_string(c.data_begin) + " has no size";
    if (c.compression == "none") {
      if (c.size != c.data_len) {
        return "uncompressed chunk at byte " + std::to_string(c.data_begin) + " claims " + std::to_string(c.size) +
               " bytes, holds " + std::to_string(c.data_len);
      }
      problem = WalkRecords(in, c.data_begin, c.data_begin + c.data_len, where, nullptr);
      if (!problem.empty()) return problem;
    } else if (c.size > kMaxBagChunkBytes) {
      return "chunk at byte " + std::to_string(c.data_begin) + " claims " + std::to_string(c.size) +
             " bytes uncompressed, more than " + std::to_string(kMaxBagChunkBytes);
    }
  }
  return "";
}

namespace {

// Walks a serialized message's fields without allocating: ROS's
// deserializer resizes every list to the length the bytes claim before
// reading it (a corrupted length of 2^32 is hundreds of GB).
class FieldWalker {
 public:
  FieldWalker(const uint8_t* data, size_t size) : p_(data), left_(size) {}
  bool skip(uint64_t n) {
    if (!ok_ || n > left_) return ok_ = false;
    p_ += n;
    left_ -= n;
    return true;
  }
  uint32_t u32() {
    if (!ok_ || left_ < 4) {
      ok_ = false;
      return 0;
    }
    const uint32_t v = p_[0] | (p_[1] << 8) | (p_[2] << 16) | (static_cast<uint32_t>(p_[3]) << 24);
    skip(4);
    return v;
  }
  bool string() { return skip(u32()); }
  bool header() { return skip(12) && string(); }  // seq, stamp, frame_id
  bool ok() const { return ok_; }

 private:
  const uint8_t* p_;
  size_t left_;
  bool ok_ = true;
};

// Whether the message's lists fit in its bytes (tf2_msgs/TFMessage and
// sensor_msgs/LaserScan, the two types read here).
bool ListsFit(const rosbag::MessageInstance& m) {
  std::vector<uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  m.write(out);
  FieldWalker w(bytes.data(), bytes.size());
  if (m.getDataType() == ros::message_traits::datatype<tf2_msgs::TFMessage>()) {
    const uint32_t n = w.u32();
    for (uint32_t k = 0; k < n && w.ok(); ++k) w.header() && w.string() && w.skip(7 * 8);
  } else if (m.getDataType() == ros::message_traits::datatype<sensor_msgs::LaserScan>()) {
    w.header() && w.skip(7 * 4) && w.skip(4ull * w.u32()) && w.skip(4ull * w.u32());
  }
  return w.ok();
}

// m.instantiate<M>(), after checking that its lists fit.
template <typename M>
boost::shared_ptr<M> Instantiate(const rosbag::MessageInstance& m, const std::string& bag_path) {
  if (m.getDataType() == ros::message_traits::datatype<M>() && !ListsFit(m)) {
    throw std::runtime_error("bag " + bag_path + " cannot be read: the " + m.getDataType() + " on " +
                             m.getTopic() + " at " + std::to_string(m.getTime().toSec()) +
                             " s is corrupted (a list longer than the message)");
  }
  return m.instantiate<M>();
}

BagRunSummary RunOnOpenBag(rosbag::Bag& bag, const BagRunOptions& options, const LocalizerNodeParams& params,
                           Localizer* localizer, const std::function<void(const ScanRecord&)>& on_scan) {
  // All transforms first: a scan's odometry is interpolated between the tf
  // messages around its stamp, as tf2 does for the node. (Seconds as doubles:
  // ros::Duration throws for a span beyond 2^31 s, which a corrupt stamp gives.)
  rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  const double span = tf_view.size() ? tf_view.getEndTime().toSec() - tf_view.getBeginTime().toSec() : 0.0;
  tf2::BufferCore tf_buffer(ros::Duration(std::min(span + 60.0, 1e9)));
  for (const rosbag::MessageInstance& m : tf_view) {
    const tf2_msgs::TFMessage::ConstPtr tf = Instantiate<tf2_msgs::TFMessage>(m, options.bag_path);
    if (!tf) continue;
    const bool is_static = m.getTopic() == "/tf_static";
    for (const auto& t : tf->transforms) tf_buffer.setTransform(t, "bag", is_static);
  }

  rosbag::View scan_view(bag, rosbag::TopicQuery(options.scan_topic));
  if (scan_view.size() == 0) {
    throw std::runtime_error("bag " + options.bag_path + " has no messages on " + options.scan_topic);
  }
  BagRunSummary summary;
  ScanDriver driver(ScanDriverParams{kStaleScanAge, params.odom_time_offset});
  bool have_first = false, have_mount = false;
  double first_stamp = 0.0, last_stamp = 0.0;
  std::string other_type;
  geometry_msgs::Transform mount;
  for (const rosbag::MessageInstance& m : scan_view) {
    const sensor_msgs::LaserScan::ConstPtr msg = Instantiate<sensor_msgs::LaserScan>(m, options.bag_path);
    if (!msg) {
      other_type = m.getDataType();
      continue;
    }
    const double stamp = msg->header.stamp.toSec();
    if (!have_first) {
      first_stamp = stamp;
      have_first = true;
    }
    last_stamp = std::max(last_stamp, stamp);
    if (stamp < first_stamp + options.start_offset) continue;
    if (options.duration >= 0.0 && stamp > first_stamp + options.start_offset + options.duration) break;
    ++summary.scans;
    const std::string problem = LaserScanProblem(*msg);
    if (!problem.empty()) {
      if (summary.scans_malformed++ == 0) summary.first_malformed = problem;
      continue;
    }
    try {
      if (!have_mount) {
        mount = tf_buffer.lookupTransform(params.base_frame_id, msg->header.frame_id, msg->header.stamp)
                    .transform;
        have_mount = true;
      }
    } catch (const tf2::TransformException&) {
      ++summary.scans_without_odometry;
      continue;
    }
    LaserScan scan;
    if (!ToCoreScan(*msg, mount, params.laser_angle_increment_override, &scan)) {
      throw std::runtime_error("laser frame '" + msg->header.frame_id + "' is tilted out of the plane");
    }
    const DrivenScan driven = driver.process(
        localizer, scan, [&](double offset, Pose2* odom_pose, std::string* error) {
          try {
            *odom_pose = ToPose2(tf_buffer
                                     .lookupTransform(params.odom_frame_id, params.base_frame_id,
                                                      msg->header.stamp + ros::Duration(offset))
                                     .transform);
          } catch (const tf2::TransformException& e) {
            *error = e.what();
            return false;
          }
          return true;
        });
    if (driven.outcome == ScanOutcome::kStale) {
      ++summary.scans_stale;
      continue;
    }
    if (driven.outcome == ScanOutcome::kNoOdometry) {
      ++summary.scans_without_odometry;
      continue;
    }
    ScanRecord record;
    record.update = driven.update;
    record.update_ms = 1000.0 * driven.filter_seconds;
    record.stamp = stamp;
    record.odom_pose = driven.odom_pose;
    record.pose_in_map = localizer->poseAt(driven.odom_pose);
    record.scan = &scan;
    ++summary.scans_processed;
    if (record.update.filter_updated) ++summary.filter_updates;
    summary.cpu_seconds_in_filter += driven.filter_seconds;
    on_scan(record);
  }
  if (!have_first) {
    throw std::runtime_error("bag " + options.bag_path + ": " + options.scan_topic + " holds " + other_type +
                             ", not sensor_msgs/LaserScan");
  }
  if (summary.scans == 0) {
    throw std::runtime_error("bag " + options.bag_path + ": no scan in the range asked for (--start " +
                             std::to_string(options.start_offset) + " s; the scans span " +
                             std::to_string(last_stamp - first_stamp) + " s)");
  }
  if (summary.scans_malformed == summary.scans) {
    throw std::runtime_error("bag " + options.bag_path + ": every scan on " + options.scan_topic +
                             " is malformed: " + summary.first_malformed);
  }
  if (summary.scans_processed == 0) {
    throw std::runtime_error("no scan of " + options.bag_path + " has odometry (tf " +
                             params.odom_frame_id + " -> " + params.base_frame_id + ")");
  }
  return summary;
}

}  // namespace

BagRunSummary RunLocalizerOnBag(const BagRunOptions& options, const LocalizerNodeParams& params,
                                Localizer* localizer,
                                const std::function<void(const ScanRecord&)>& on_scan) {
  const std::string structure = BagStructureProblem(options.bag_path);
  if (!structure.empty()) throw std::runtime_error("bag " + options.bag_path + " cannot be read: " + structure);
  rosbag::Bag bag;
  try {
    bag.open(options.bag_path, rosbag::bagmode::Read);
    return RunOnOpenBag(bag, options, params, localizer, on_scan);
  } catch (const rosbag::BagException& e) {
    // A truncated or corrupted bag fails while it is read, not only when opened.
    throw std::runtime_error("bag " + options.bag_path + " cannot be read: " + e.what());
  } catch (const ros::Exception& e) {
    throw std::runtime_error("bag " + options.bag_path + ": " + e.what());
  }
}

}  // namespace tag_amcl
