// `jointflow-record export`: a recording back to the interchange CSV (so jointflow-offline reads
// it), to angle CSVs in jointflow-offline's format (so a live run can be compared to it) and to
// parameters CSVs in jointflow-offline's --params-out format (so `jointflow-eval plot --params`
// and `jointflow-eval --params` work on live recordings).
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
#include "csv_output.hpp"  // clients/offline: the params CSV layout, one implementation for both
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
  // By topic (jointflow/params, jointflow/boundary), then joint, in recorded order.
  std::map<std::string, std::map<std::string, std::vector<recording::JointParameters>>> params;
  std::size_t params_unparsed = 0;  // parameter messages that did not decode
  config::Config config;
  bool has_config = false;
  std::vector<std::string> warnings;
};

Result<Loaded> load(const std::string& path) {
  Loaded L;
  std::map<std::uint16_t, std::string> schema_of_channel;
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::string> topic_of_channel;
  mcap::ReadVisitor v;
  v.on_schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.on_channel = [&](const mcap::Channel& c) {
    schema_of_channel[c.id] = c.topic == recording::kTopicImu || c.topic == recording::kTopicAngle ||
                                      c.topic == recording::kTopicParams || c.topic == recording::kTopicBoundary
                                  ? schema_names[c.schema_id] : "";
    topic_of_channel[c.id] = c.topic;
  };
  v.on_message = [&](const mcap::Message& m) {
    const std::string& schema = schema_of_channel[m.channel_id];
    if (schema == "jointflow.recording.ImuSample") {
      recording::ImuSample s;
      if (s.ParseFromArray(m.data.data(), int(m.data.size()))) L.imu.push_back(std::move(s));
    } else if (schema == "jointflow.recording.JointAngle") {
      recording::JointAngle a;
      if (a.ParseFromArray(m.data.data(), int(m.data.size()))) L.angles[a.joint_id()].push_back(std::move(a));
    } else if (schema == "jointflow.recording.JointParameters") {
      recording::JointParameters p;
      if (p.ParseFromArray(m.data.data(), int(m.data.size())))
        L.params[topic_of_channel[m.channel_id]][p.joint_id()].push_back(std::move(p));
      else
        ++L.params_unparsed;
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
  if (L.params_unparsed)
    L.warnings.push_back(std::to_string(L.params_unparsed) + " parameter message(s) did not decode, skipped");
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
    while (auto p = pairer.next()) pairs.push_back(p->pair);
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
    AngleOutput o;
    o.t = a.time_s();
    o.angle = a.angle();
    o.angle_gyro = a.angle_gyro();
    o.angle_acc = a.angle_acc();
    o.params_version = a.params_version();
    o.status = AngleStatus(a.status());
    o.lost_sensors = a.lost_sensors();
    // A code that names no zero source (a hostile or newer recording) is written "unknown",
    // whatever its size (a plain cast to the 8-bit enum would wrap 256 to "uncalibrated").
    o.zero_source = zero_source_name(static_cast<int>(a.zero_source()), nullptr)
                        ? static_cast<ZeroSource>(a.zero_source())
                        : static_cast<ZeroSource>(std::numeric_limits<std::uint8_t>::max());
    if (a.has_angle_sigma()) o.sigma = a.angle_sigma();  // else NaN (older recordings)
    io::append_angle_csv_row(out, o);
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

// A recorded JointParameters as the core's ParamsUpdate, which the offline writer formats. Values
// outside their field's range (a corrupt or foreign recording) are refused, not written.
Result<ParamsUpdate> to_update(const recording::JointParameters& m) {
  ParamsUpdate u;
  const auto where = [&] { return "jointflow/params of joint '" + m.joint_id() + "', boundary " +
                                  std::to_string(m.boundary_index()); };
  if (m.kind() > 1) return Status::data(where() + ": kind " + std::to_string(m.kind()) + " is not 0 (window) or 1 (check)");
  if (m.status() > 3) return Status::data(where() + ": status " + std::to_string(m.status()) + " is not a FIT_* value");
  u.version = m.version();
  u.boundary_index = m.boundary_index();
  u.boundary_sample = m.boundary_sample();
  u.window_index = m.window_index();
  u.kind = m.kind() == 0 ? BoundaryKind::Window : BoundaryKind::Check;
  u.status = static_cast<FitStatus>(m.status());
  u.has_params = m.has_params();
  auto vec = [&](const google::protobuf::RepeatedField<double>& f, Vec3& v, const char* name) -> Status {
    if (f.size() != 3) return Status::data(where() + ": " + name + " has " + std::to_string(f.size()) + " values, not 3");
    v = Vec3(f.Get(0), f.Get(1), f.Get(2));
    return Status::ok();
  };
  if (u.has_params) {
    if (Status s = vec(m.j_t(), u.params.j_t, "j_t"); !s) return s;
    if (Status s = vec(m.j_s(), u.params.j_s, "j_s"); !s) return s;
    if (Status s = vec(m.o_t(), u.params.o_t, "o_t"); !s) return s;
    if (Status s = vec(m.o_s(), u.params.o_s, "o_s"); !s) return s;
  }
  u.fit_first_sample = m.fit_first_sample();
  u.fit_last_sample = m.fit_last_sample();
  u.t_begin = m.t_begin();
  u.t_end = m.t_end();
  u.cost_j = m.cost_j();
  u.cost_o = m.cost_o();
  // Recorded since JointParameters carries it; older recordings lack it: nan there.
  u.axis_info = m.has_axis_info() ? m.axis_info() : std::numeric_limits<double>::quiet_NaN();
  u.slip_sample = m.slip_sample();
  u.note = m.note();
  return u;
}

// The rows jointflow-offline --params-out writes for the same run: every scheduled window and
// each slip refit, in boundary order. A restarted fitter (new session) starts its own sequence,
// kept in recorded order. Boundaries missing from the recording (a gap in boundary_index within
// a session) are counted and reported: rows may be missing then.
int write_params(const std::string& path, const std::string& topic,
                 const std::vector<recording::JointParameters>& msgs) {
  std::string out = std::string(offline::kParamsCsvHeader) + "\n";
  std::uint64_t last_version = 0, last_session = 0, last_boundary = 0, missing = 0;
  std::size_t rows = 0;
  bool first = true;
  for (const auto& m : msgs) {
    if (m.end_of_stream()) continue;  // the boundary topic's end marker: no parameters
    const bool new_session = first || m.session() != last_session;
    if (new_session) last_version = 0;
    else if (m.boundary_index() > last_boundary + 1) missing += m.boundary_index() - last_boundary - 1;
    first = false;
    last_session = m.session();
    last_boundary = m.boundary_index();
    auto u = to_update(m);
    if (!u) return fail(u.status().message());
    const bool wanted = offline::params_row_wanted(*u, last_version);
    last_version = u->version;
    if (!wanted) continue;
    offline::append_params_row(out, *u);
    out += '\n';
    ++rows;
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !f.write(out.data(), std::streamsize(out.size())) || !f.flush()) return fail(path + ": cannot write");
  std::printf("%s: %zu parameter rows (scheduled windows and slip refits) from %zu messages of %s\n", path.c_str(),
              rows, msgs.size(), topic.c_str());
  if (missing)
    std::fprintf(stderr,
                 "jointflow-record export: warning: %s: %llu boundaries are not in the recording (%s keeps only "
                 "the newest per joint): rows may be missing\n",
                 path.c_str(), static_cast<unsigned long long>(missing), topic.c_str());
  return 0;
}

// Per joint, the boundary topic when the recording has it (lockstep: every boundary, none lost),
// else the params topic (live: KEEP_LAST 1, complete unless the recorder fell behind).
std::map<std::string, std::pair<std::string, const std::vector<recording::JointParameters>*>> params_by_joint(
    const Loaded& L) {
  std::map<std::string, std::pair<std::string, const std::vector<recording::JointParameters>*>> out;
  for (const char* topic : {recording::kTopicParams, recording::kTopicBoundary}) {
    auto t = L.params.find(topic);
    if (t == L.params.end()) continue;
    for (const auto& [joint, msgs] : t->second) {
      const bool has_data = std::any_of(msgs.begin(), msgs.end(), [](const auto& m) { return !m.end_of_stream(); });
      if (has_data) out[joint] = {topic, &msgs};  // boundary (second) replaces params
    }
  }
  return out;
}

int export_params(const ExportOptions& opt, const Loaded& L) {
  const auto by_joint = params_by_joint(L);
  const auto pos = opt.params_out.find("{joint}");
  if (pos != std::string::npos) {
    if (by_joint.empty()) return fail("the recording holds no parameters (topics jointflow/params, jointflow/boundary)");
    for (const auto& [joint, src] : by_joint) {
      std::string path = opt.params_out;
      path.replace(pos, 7, joint);
      if (int rc = write_params(path, src.first, *src.second)) return rc;
    }
    return 0;
  }
  std::string joint = opt.joint;
  if (joint.empty()) {
    if (by_joint.size() != 1) {
      std::string known;
      for (const auto& [j, src] : by_joint) known += " " + j;
      return fail("parameters of which joint? pass --joint ID or put {joint} in the --params path (joints:" +
                  (known.empty() ? std::string(" none recorded") : known) + ")");
    }
    joint = by_joint.begin()->first;
  }
  auto it = by_joint.find(joint);
  if (it == by_joint.end())
    return fail("no parameters of joint '" + joint + "' in the recording (topics jointflow/params, jointflow/boundary)");
  return write_params(opt.params_out, it->second.first, *it->second.second);
}

}  // namespace

int run_export(const ExportOptions& opt) {
  if (opt.csv_out.empty() && opt.angles_out.empty() && opt.params_out.empty())
    return fail("nothing to do: pass --csv, --angles and/or --params");
  auto L = load(opt.input);
  if (!L) return fail(L.status().message());
  for (const auto& w : L->warnings) std::fprintf(stderr, "jointflow-record export: warning: %s\n", w.c_str());
  if (!opt.csv_out.empty())
    if (int rc = export_imu(opt, *L)) return rc;
  if (!opt.angles_out.empty())
    if (int rc = export_angles(opt, *L)) return rc;
  if (!opt.params_out.empty())
    if (int rc = export_params(opt, *L)) return rc;
  return 0;
}

}  // namespace jointflow::record
