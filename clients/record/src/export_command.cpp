// `jointflow-record export`: a recording back to the interchange CSV (so jointflow-offline reads
// it) and to angle CSVs in jointflow-offline's format (so a live run can be compared to it).
// Sensor samples are paired exactly like the fitter and fusion services pair them
// (svc::JointPairer, same tolerance), which is what makes the offline run on the export
// reproduce a lockstep replay.
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <vector>

#include "config.pb.h"
#include "file_commands.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/mcap/reader.hpp"
#include "jointflow/recording/conventions.hpp"
#include "jointflow/svc/pairing.hpp"
#include "recording.pb.h"

namespace jointflow::record {

namespace {

constexpr unsigned kEndOfStream = 4;  // IMU_END_OF_STREAM in idl/jointflow.idl
constexpr std::int64_t kDefaultTolerance = 2'000'000;

int fail(const std::string& m) {
  std::fprintf(stderr, "jointflow-record export: %s\n", m.c_str());
  return 1;
}

svc::StampedReading reading(const recording::ImuSample& s) {
  svc::StampedReading r;
  r.seq = s.seq();
  r.timestamp_ns = s.timestamp_ns();
  r.time_s = s.time_s();
  for (int i = 0; i < 3 && i < s.gyro_size(); ++i) r.gyr[i] = s.gyro(i);
  for (int i = 0; i < 3 && i < s.accel_size(); ++i) r.acc[i] = s.accel(i);
  r.publish_ns = s.publish_ns();
  return r;
}

struct Loaded {
  std::vector<recording::ImuSample> imu;                         // recorded order
  std::map<std::string, std::vector<recording::JointAngle>> angles;  // by joint
  config::Config config;
  bool has_config = false;
  std::vector<std::string> warnings;
};

Result<Loaded> load(const std::string& path) {
  Loaded L;
  std::map<std::uint16_t, std::string> schema_of_channel;
  std::map<std::uint16_t, std::string> schema_names;
  mcap::ReadVisitor v;
  v.on_schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.on_channel = [&](const mcap::Channel& c) {
    schema_of_channel[c.id] = c.topic == recording::kTopicImu || c.topic == recording::kTopicAngle
                                  ? schema_names[c.schema_id] : "";
  };
  v.on_message = [&](const mcap::Message& m) {
    const std::string& schema = schema_of_channel[m.channel_id];
    if (schema == "jointflow.recording.ImuSample") {
      recording::ImuSample s;
      if (s.ParseFromArray(m.data.data(), int(m.data.size()))) L.imu.push_back(std::move(s));
    } else if (schema == "jointflow.recording.JointAngle") {
      recording::JointAngle a;
      if (a.ParseFromArray(m.data.data(), int(m.data.size()))) L.angles[a.joint_id()].push_back(std::move(a));
    }
  };
  v.on_metadata = [&](const mcap::Metadata& md) {
    if (md.name != recording::kMetaConfig || L.has_config) return;
    auto it = md.metadata.find("text");
    if (it != md.metadata.end() && !it->second.empty())
      L.has_config = google::protobuf::TextFormat::ParseFromString(it->second, &L.config);
  };
  mcap::ReadOptions o;
  o.tolerate_damage = true;
  auto r = mcap::read_file(path, v, o);
  if (!r) return r.status();
  if (!r->damage.empty()) L.warnings.push_back("damaged file, exporting what precedes: " + r->damage);
  if (r->truncated) L.warnings.push_back("truncated file, exporting every whole chunk");
  return L;
}

int export_imu(const ExportOptions& opt, const Loaded& L) {
  std::string prox = opt.proximal, dist = opt.distal;
  std::int64_t tol = opt.pair_tolerance_ns;
  if (tol < 0) tol = L.has_config && L.config.live().pair_tolerance_ns() > 0 ? L.config.live().pair_tolerance_ns()
                                                                             : kDefaultTolerance;
  if (prox.empty() || dist.empty()) {
    const config::Joint* joint = nullptr;
    if (L.has_config) {
      for (const auto& j : L.config.joint())
        if (j.id() == opt.joint || (opt.joint.empty() && L.config.joint_size() == 1)) joint = &j;
    }
    if (!joint) {
      std::string known;
      for (const auto& j : L.config.joint()) known += " " + j.id();
      return fail(opt.joint.empty()
                      ? "which sensors? pass --joint ID (joints in the recording's config:" + known +
                            ") or --proximal and --distal"
                      : "joint '" + opt.joint + "' is not in the recording's config (joints:" + known + ")");
    }
    if (prox.empty()) prox = joint->proximal();
    if (dist.empty()) dist = joint->distal();
  }

  svc::JointPairer pairer(tol);
  std::vector<ImuPairSample> pairs;
  std::size_t n_prox = 0, n_dist = 0;
  auto drain = [&] {
    while (auto p = pairer.next()) pairs.push_back(p->s);
  };
  for (const auto& s : L.imu) {
    const bool is_prox = s.sensor_id() == prox, is_dist = s.sensor_id() == dist;
    if (!is_prox && !is_dist) continue;
    if (s.flags() & kEndOfStream) {
      if (is_prox) pairer.end_proximal();
      if (is_dist) pairer.end_distal();
    } else {
      if (is_prox) { pairer.add_proximal(reading(s)); ++n_prox; }
      if (is_dist) { pairer.add_distal(reading(s)); ++n_dist; }
    }
    drain();
  }
  pairer.end_proximal();
  pairer.end_distal();
  drain();
  if (pairs.empty())
    return fail("no paired samples of '" + prox + "' (" + std::to_string(n_prox) + " samples) and '" + dist +
                "' (" + std::to_string(n_dist) + " samples)");
  if (Status s = io::write_interchange_csv(opt.csv_out, pairs); !s) return fail(s.message());
  std::printf("%s: %zu paired samples (%s = T, %s = S), %llu unpaired dropped\n", opt.csv_out.c_str(),
              pairs.size(), prox.c_str(), dist.c_str(), static_cast<unsigned long long>(pairer.dropped()));
  return 0;
}

int write_angles(const std::string& path, std::vector<recording::JointAngle> rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.index() < b.index(); });
  std::string out = std::string(io::kAngleCsvHeader) + "\n";
  for (const auto& a : rows) {
    AngleOutput o;  // for the status label only (sensor_lost names its sensors)
    o.status = AngleStatus(a.status());
    o.lost_sensors = a.lost_sensors();
    io::append_angle_csv_row(out, a.time_s(), a.angle(), a.angle_gyro(), a.angle_acc(), a.params_version(),
                             status_label(o).c_str(), zero_source_name(static_cast<int>(a.zero_source())),
                             a.has_angle_sigma() ? a.angle_sigma() : std::numeric_limits<double>::quiet_NaN());
    out += '\n';
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !f.write(out.data(), std::streamsize(out.size())) || !f.flush())
    return fail(path + ": cannot write");
  std::printf("%s: %zu angles\n", path.c_str(), rows.size());
  return 0;
}

int export_angles(const ExportOptions& opt, const Loaded& L) {
  const auto pos = opt.angles_out.find("{joint}");
  if (pos != std::string::npos) {
    if (L.angles.empty()) return fail("the recording holds no angles");
    for (const auto& [joint, rows] : L.angles) {
      std::string path = opt.angles_out;
      path.replace(pos, 7, joint);
      if (int rc = write_angles(path, rows)) return rc;
    }
    return 0;
  }
  std::string joint = opt.joint;
  if (joint.empty()) {
    if (L.angles.size() != 1) {
      std::string known;
      for (const auto& [j, rows] : L.angles) known += " " + j;
      return fail("angles of which joint? pass --joint ID or put {joint} in the --angles path (joints:" + known + ")");
    }
    joint = L.angles.begin()->first;
  }
  auto it = L.angles.find(joint);
  if (it == L.angles.end()) return fail("no angles of joint '" + joint + "' in the recording");
  return write_angles(opt.angles_out, it->second);
}

}  // namespace

int run_export(const ExportOptions& opt) {
  if (opt.csv_out.empty() && opt.angles_out.empty()) return fail("nothing to do: pass --csv and/or --angles");
  auto L = load(opt.input);
  if (!L) return fail(L.status().message());
  for (const auto& w : L->warnings) std::fprintf(stderr, "jointflow-record export: warning: %s\n", w.c_str());
  if (!opt.csv_out.empty())
    if (int rc = export_imu(opt, *L)) return rc;
  if (!opt.angles_out.empty())
    if (int rc = export_angles(opt, *L)) return rc;
  return 0;
}

}  // namespace jointflow::record
