#include "jointflow/svc/config.hpp"
#include "jointflow/svc/input_limits_config.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cctype>
#include <arpa/inet.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "jointflow/svc/config_ranges.hpp"

namespace jointflow::svc {
namespace {

namespace pb = google::protobuf;

// Collects the parser's messages as "file:line:col: message" (protobuf counts from 0).
class Collector : public pb::io::ErrorCollector {
 public:
  explicit Collector(std::string name) : name_(std::move(name)) {}
  void AddError(int line, int column, const std::string& message) override {
    add("error", line, column, message);
  }
  void AddWarning(int line, int column, const std::string& message) override {
    add("warning", line, column, message);
  }
  const std::string& text() const { return text_; }

 private:
  void add(const char* what, int line, int column, const std::string& m) {
    if (!text_.empty()) text_ += "\n";
    text_ += name_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
             what + ": " + m;
  }
  std::string name_;
  std::string text_;
};

// True for "a.b.c.d:port": four decimal octets 0..255 and a port 1..65535.
bool ipv4_host_port(const std::string& ds) {
  const auto colon = ds.rfind(':');
  if (colon == std::string::npos || colon + 1 >= ds.size() || colon > 15) return false;
  const std::string host = ds.substr(0, colon), port = ds.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
  const long p = std::stol(port);
  if (p < 1 || p > 65535) return false;
  int parts = 0;
  std::size_t at = 0;
  while (at <= host.size()) {
    const auto dot = std::min(host.find('.', at), host.size());
    const std::string part = host.substr(at, dot - at);
    if (part.empty() || part.size() > 3 || part.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(part) > 255)
      return false;
    ++parts;
    at = dot + 1;
  }
  return parts == 4;
}

// dds.system_id, dds.discovery_server, dds.discovery_server_id: Ok, or InvalidArgument
// "<at(field)>: dds.<field>: what is wrong". A system id is a DDS partition name, where * ? [ ]
// are wildcards (a pipeline named "*" would join every system): hence the narrow alphabet.
Status check_fleet_fields(const config::DdsConfig& d, const std::function<std::string(const char*)>& at) {
  auto bad = [&](const char* field, const std::string& what) {
    return Status::invalid(at(field) + ": dds." + field + ": " + what);
  };
  const std::string& id = d.system_id();
  if (id.size() > 64) return bad("system_id", "at most 64 characters (has " + std::to_string(id.size()) + ")");
  for (const char ch : id)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-')
      return bad("system_id", "only A-Z a-z 0-9 . _ - allowed (found '" + std::string(1, ch) + "')");
  const std::string& ds = d.discovery_server();
  if (!ds.empty() && !ipv4_host_port(ds))
    return bad("discovery_server", "must be IPv4 'a.b.c.d:port' with port 1..65535, got '" + ds + "'");
  if (d.discovery_server_id() > 255) return bad("discovery_server_id", "must be 0..255");
  if (d.discovery_server_id() != 0 && ds.empty()) return bad("discovery_server_id", "set without discovery_server");
  return Status::ok();
}

// Points validation errors at the field's line using the parser's location tree.
class Locator {
 public:
  Locator(std::string name, const pb::TextFormat::ParseInfoTree* tree)
      : name_(std::move(name)), tree_(tree) {}
  std::string at(const pb::TextFormat::ParseInfoTree* tree, const pb::Message& m,
                 const std::string& field, int index = -1) const {
    const auto* fd = m.GetDescriptor()->FindFieldByName(field);
    int line = -1, col = -1;
    if (tree && fd) {
      auto loc = tree->GetLocation(fd, index);
      line = loc.line;
      col = loc.column;
    }
    if (line < 0) return name_;
    return name_ + ":" + std::to_string(line + 1) + ":" + std::to_string(col + 1);
  }
  const pb::TextFormat::ParseInfoTree* root() const { return tree_; }

 private:
  std::string name_;
  const pb::TextFormat::ParseInfoTree* tree_;
};

void apply(const config::FitterConfig& c, FitterParams& f) {
  if (c.has_window()) f.window = c.window();
  if (c.has_order()) f.order = c.order();
  if (c.has_hop()) f.hop = c.hop();
  if (c.has_ekf_q()) f.ekf_q = c.ekf_q();
  if (c.has_ekf_r()) f.ekf_r = c.ekf_r();
  if (c.has_ekf_p0()) f.ekf_p0 = c.ekf_p0();
  if (c.has_check_every()) f.check_every = c.check_every();
  if (c.has_min_gyro_rms()) f.min_gyro_rms = c.min_gyro_rms();
  if (c.has_min_axis_info()) f.min_axis_info = c.min_axis_info();
  if (c.has_max_rel_cost_j()) f.max_rel_cost_j = c.max_rel_cost_j();
  if (c.has_min_pos_info()) f.min_pos_info = c.min_pos_info();
  if (c.has_max_offset()) f.max_offset = c.max_offset();
  if (c.has_multistart_grid()) f.multistart_grid = c.multistart_grid();
  if (c.has_slip_detection()) f.slip_detection = c.slip_detection();
  if (c.has_slip_ratio()) f.slip_ratio = c.slip_ratio();
  if (c.has_slip_floor()) f.slip_floor = c.slip_floor();
  if (c.has_slip_blocks()) f.slip_blocks = c.slip_blocks();
  if (c.has_slip_min_refit()) f.slip_min_refit = c.slip_min_refit();
  if (c.has_flexion_sign()) f.flexion_sign = c.flexion_sign();
  if (c.has_window_s()) f.window_s = c.window_s();
  if (c.has_check_s()) f.check_s = c.check_s();
  if (c.has_fit_stride()) f.fit_stride = c.fit_stride();
  if (c.has_max_fit_rate_hz()) f.max_fit_rate_hz = c.max_fit_rate_hz();
  if (c.has_refit_smoothing_s()) f.refit_smoothing_s = c.refit_smoothing_s();
  if (c.has_slip_axis_jump_deg()) f.slip_axis_jump_deg = c.slip_axis_jump_deg();
}

void apply(const config::FusionConfig& c, FusionParams& f) {
  if (c.has_ckf_q()) f.ckf_q = c.ckf_q();
  if (c.has_ckf_r()) f.ckf_r = c.ckf_r();
  if (c.has_ckf_p0()) f.ckf_p0 = c.ckf_p0();
  if (c.has_history()) f.history = c.history();
  if (c.has_acc_smoothing_s()) f.acc_smoothing_s = c.acc_smoothing_s();
  if (c.has_adaptive_r_tau_s()) f.adaptive_r_tau_s = c.adaptive_r_tau_s();
  if (c.has_min_in_plane_acc()) f.min_in_plane_acc = c.min_in_plane_acc();
  if (c.has_history_s()) f.history_s = c.history_s();
  if (c.has_warm_up_s()) f.warm_up_s = c.warm_up_s();
}

// Rules that involve more than one field (each field's own range is checked by
// check_config_ranges before anything else).
Status check_between_fields(const LoadedConfig& out, const Locator& loc, const pb::TextFormat::ParseInfoTree& tree) {
  const auto& c = out.pb;
  const auto* root = c.GetDescriptor();
  // A consumer reports its progress every progress_every samples and the gateway never runs more
  // than max_in_flight ahead of the last report: with progress_every > max_in_flight the gateway
  // waits for a report that never comes. Half leaves room for the consumers' two-sample look-ahead.
  if (out.progress_every() > out.max_in_flight() / 2) {
    const auto* t = tree.GetTreeForNested(root->FindFieldByName("lockstep"), -1);
    const char* f = c.lockstep().progress_every() ? "progress_every" : "max_in_flight";
    return Status::invalid(loc.at(t, c.lockstep(), f) + ": lockstep." + f + ": progress_every (" +
                           std::to_string(out.progress_every()) + ") must be at most max_in_flight / 2 (" +
                           std::to_string(out.max_in_flight()) + " / 2)");
  }
  const auto& g = c.gateway();
  const auto* gt = tree.GetTreeForNested(root->FindFieldByName("gateway"), -1);
  if (!g.udp().bind_address().empty()) {
    in_addr a{};
    if (inet_pton(AF_INET, g.udp().bind_address().c_str(), &a) != 1) {
      const auto* t = gt ? gt->GetTreeForNested(g.GetDescriptor()->FindFieldByName("udp"), -1) : nullptr;
      return Status::invalid(loc.at(t, g.udp(), "bind_address") + ": gateway.udp.bind_address: '" +
                             g.udp().bind_address() + "' is not an IPv4 address (a.b.c.d)");
    }
  }
  // A frame carries at most 128 readings (idl/jointflow.idl ImuFrame): every sensor of each tick.
  if (static_cast<unsigned>(c.sensor_size()) * out.batch_ticks() > 128) {
    return Status::invalid(loc.at(gt, g, g.batch_ticks() ? "batch_ticks" : "imu_layout") + ": gateway." +
                           (g.batch_ticks() ? "batch_ticks" : "imu_layout") + ": " + std::to_string(c.sensor_size()) +
                           " sensors x batch_ticks " + std::to_string(out.batch_ticks()) +
                           " exceeds the 128 readings of an ImuFrame (lower batch_ticks or use imu_layout: "
                           "IMU_LAYOUT_PER_READING)");
  }
  // The simulated source is held in memory (about 200 bytes per row): at most 1e7 rows.
  const double sim_rows = (g.sim().duration_s() > 0 ? g.sim().duration_s() : 90.0) *
                          (g.sim().rate_hz() > 0 ? g.sim().rate_hz() : 100.0);
  if (sim_rows > 1e7) {
    const auto* t = gt ? gt->GetTreeForNested(g.GetDescriptor()->FindFieldByName("sim"), -1) : nullptr;
    const char* f = g.sim().duration_s() > 0 ? "duration_s" : "rate_hz";
    return Status::invalid(loc.at(t, g.sim(), f) + ": gateway.sim." + f + ": duration_s x rate_hz is " +
                           std::to_string(static_cast<long long>(sim_rows)) + " rows, at most 10000000");
  }
  return Status::ok();
}

}  // namespace

unsigned LoadedConfig::params_wait_ms() const {
  return pb.lockstep().params_wait_ms() ? pb.lockstep().params_wait_ms() : 10000;
}
unsigned LoadedConfig::max_in_flight() const {
  return pb.lockstep().max_in_flight() ? pb.lockstep().max_in_flight() : 256;
}
unsigned LoadedConfig::consumers_wait_ms() const {
  return pb.lockstep().consumers_wait_ms() ? pb.lockstep().consumers_wait_ms() : 30000;
}
unsigned LoadedConfig::progress_stall_ms() const {
  return pb.lockstep().progress_stall_ms() ? pb.lockstep().progress_stall_ms() : consumers_wait_ms();
}
unsigned LoadedConfig::progress_every() const {
  return pb.lockstep().progress_every() ? pb.lockstep().progress_every() : 32;
}
unsigned LoadedConfig::sensor_lost_ms() const {
  return pb.live().sensor_lost_ms() ? pb.live().sensor_lost_ms() : 60;
}

unsigned LoadedConfig::stale_after_boundaries() const {
  return pb.live().stale_after_boundaries() ? pb.live().stale_after_boundaries() : 8;
}
long long LoadedConfig::pair_tolerance_ns() const {
  return pb.live().pair_tolerance_ns() ? pb.live().pair_tolerance_ns() : 2'000'000;
}
std::string LoadedConfig::resolve(const std::string& p) const {
  if (p.empty()) return p;
  std::filesystem::path fp(p);
  if (fp.is_absolute() || dir.empty()) return p;
  return (std::filesystem::path(dir) / fp).lexically_normal().string();
}

Result<LoadedConfig> parse_config(const std::string& text, const std::string& name,
                                  const std::string& dir) {
  LoadedConfig out;
  out.path = name;
  out.dir = dir;
  Collector errors(name);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  pb::TextFormat::ParseInfoTree tree;
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &out.pb)) return Status::parse(errors.text());
  const Locator loc(name, &tree);
  const auto& c = out.pb;
  // Every scalar against its documented range (idl/config.proto), at the field's own line.
  if (Status st = check_config_ranges(c, &tree, name); !st) return st;

  if (c.sensor_size() == 0) return Status::invalid(name + ": sensor: at least one sensor is needed");
  std::set<std::string> sensors;
  for (int i = 0; i < c.sensor_size(); ++i) {
    const auto* t = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("sensor"), i);
    const auto& s = c.sensor(i);
    if (s.id().empty())
      return Status::invalid(loc.at(t, s, "id") + ": sensor[" + std::to_string(i) +
                             "].id: must not be empty");
    if (!sensors.insert(s.id()).second)
      return Status::invalid(loc.at(t, s, "id") + ": sensor[" + std::to_string(i) +
                             "].id: duplicate sensor id '" + s.id() + "'");
  }
  if (c.joint_size() == 0) return Status::invalid(name + ": joint: at least one joint is needed");
  std::set<std::string> joints;
  for (int i = 0; i < c.joint_size(); ++i) {
    const auto* t = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("joint"), i);
    const auto& j = c.joint(i);
    const std::string jn = "joint[" + std::to_string(i) + "]";
    if (j.id().empty()) return Status::invalid(loc.at(t, j, "id") + ": " + jn + ".id: must not be empty");
    if (!joints.insert(j.id()).second)
      return Status::invalid(loc.at(t, j, "id") + ": " + jn + ".id: duplicate joint id '" + j.id() + "'");
    for (const char* f : {"proximal", "distal"}) {
      const std::string& v = std::string(f) == "proximal" ? j.proximal() : j.distal();
      if (!sensors.count(v))
        return Status::invalid(loc.at(t, j, f) + ": " + jn + "." + f + ": unknown sensor '" + v + "'");
    }
    if (j.proximal() == j.distal())
      return Status::invalid(loc.at(t, j, "distal") + ": " + jn + ".distal: same sensor as proximal");
    JointConfig spec;
    spec.id = j.id();
    spec.proximal = j.proximal();
    spec.distal = j.distal();
    apply(c.fitter(), spec.params.fitter);
    apply(j.fitter(), spec.params.fitter);
    apply(c.fusion(), spec.params.fusion);
    apply(j.fusion(), spec.params.fusion);
    if (j.has_zero()) {
      const config::ZeroReferenceConfig& zc = j.zero();
      // t0 = t1 = 0 with auto_standing = no explicit interval (both proto3 defaults).
      if (!zc.has_auto_standing() || zc.t0() != 0.0 || zc.t1() != 0.0) {
        spec.params.zero.at = ZeroReference{true, zc.t0(), zc.t1(), zc.angle_deg()};
      }
      if (zc.has_auto_standing()) {
        const config::StandingZeroConfig& sc = zc.auto_standing();
        StandingZero st;
        st.enabled = true;
        st.angle_deg = sc.angle_deg();
        if (sc.has_min_still_s()) st.min_still_s = sc.min_still_s();
        if (sc.has_max_gyro()) st.max_gyro = sc.max_gyro();
        if (sc.has_max_acc_dev()) st.max_acc_dev = sc.max_acc_dev();
        if (const Status zs = validate(st); !zs) {
          const auto* zt = t ? t->GetTreeForNested(j.GetDescriptor()->FindFieldByName("zero"), -1) : nullptr;
          return Status::invalid(loc.at(zt, zc, "auto_standing") + ": " + jn + ".zero." + zs.message());
        }
        spec.params.zero.standing = st;
      }
    }
    if (const Status zv = validate(spec.params.zero); !zv)
      return Status::invalid(loc.at(t, j, "zero") + ": " + jn + "." + zv.message());
    if (!j.initial_params_file().empty()) {
      const std::string path = out.resolve(j.initial_params_file());
      Result<WarmStart> w = read_params_file(path);
      if (!w)
        return Status::invalid(loc.at(t, j, "initial_params_file") + ": " + jn + ".initial_params_file: " +
                               w.status().message());
      if (!w->joint.empty() && w->joint != j.id())
        return Status::invalid(loc.at(t, j, "initial_params_file") + ": " + jn + ".initial_params_file: " + path +
                               " holds joint '" + w->joint + "', not '" + j.id() + "'");
      spec.params.fitter.warm_start = *w;
    }
    if (!j.save_params_file().empty()) spec.save_params_file = out.resolve(j.save_params_file());
    // The core's own validation, so the services accept exactly what jointflow-offline accepts.
    if (const Status fi = validate(spec.params.fitter); !fi) {
      const bool own = j.has_fitter();
      return Status::invalid((own ? loc.at(t, j, "fitter") : loc.at(&tree, c, "fitter")) + ": " +
                             (own ? jn + ".fitter." : std::string("fitter.")) + fi.message());
    }
    if (const Status fs = validate(spec.params.fusion); !fs) {
      const bool own = j.has_fusion();
      return Status::invalid((own ? loc.at(t, j, "fusion") : loc.at(&tree, c, "fusion")) + ": " +
                             (own ? jn + ".fusion." : std::string("fusion.")) + fs.message());
    }
    // The history holds a whole window: one rule with jointflow-offline (core
    // fit_history_to_window): derived when not given, refused when given shorter than the window.
    const bool history_s_given = c.fusion().has_history_s() || (j.has_fusion() && j.fusion().has_history_s());
    if (const Status h = fit_history_to_window(spec.params, history_s_given); !h) {
      // Named where the history that is too short was given: the joint's own fusion, or the top level's.
      const char* field = spec.params.fusion.history > 0 ? "history" : "history_s";
      const pb::FieldDescriptor* fd = config::FusionConfig::descriptor()->FindFieldByName(field);
      const bool own = j.has_fusion() && j.fusion().GetReflection()->HasField(j.fusion(), fd);
      const auto* ft = own ? (t ? t->GetTreeForNested(j.GetDescriptor()->FindFieldByName("fusion"), -1) : nullptr)
                           : tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("fusion"), -1);
      return Status::invalid(loc.at(ft, own ? j.fusion() : c.fusion(), field) + ": " +
                             (own ? jn + ".fusion." : std::string("fusion.")) + h.message());
    }
    out.joints.push_back(spec);
  }
  if (c.dds().imu_best_effort() && c.mode() == config::Config::LOCKSTEP) {
    const auto* t = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("dds"), -1);
    return Status::invalid(loc.at(t, c.dds(), "imu_best_effort") +
                           ": dds.imu_best_effort: mode LOCKSTEP needs every IMU sample (RELIABLE)");
  }
  const auto* dds_tree = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("dds"), -1);
  if (Status st = check_fleet_fields(c.dds(), [&](const char* field) { return loc.at(dds_tree, c.dds(), field); });
      !st)
    return st;
  out.profiles_file = out.resolve(c.dds().profiles_file());
  if (!out.profiles_file.empty() && !std::filesystem::exists(out.profiles_file)) {
    const auto* t = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("dds"), -1);
    return Status::invalid(loc.at(t, c.dds(), "profiles_file") + ": dds.profiles_file: no such file '" +
                           out.profiles_file + "'");
  }
  if (c.dds().has_security()) {
    const auto* dt = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("dds"), -1);
    const auto* st = dt ? dt->GetTreeForNested(c.dds().GetDescriptor()->FindFieldByName("security"), -1) : nullptr;
    const auto& sec = c.dds().security();
    auto& o = out.security;
    o.enabled = true;
    struct File {
      const char* field;
      const std::string& value;
      std::string& resolved;
      bool required;
    };
    const File files[] = {{"identity_ca", sec.identity_ca(), o.identity_ca, true},
                          {"identity_certificate", sec.identity_certificate(), o.identity_certificate, true},
                          {"private_key", sec.private_key(), o.private_key, true},
                          {"permissions_ca", sec.permissions_ca(), o.permissions_ca, false},
                          {"governance", sec.governance(), o.governance, true},
                          {"permissions", sec.permissions(), o.permissions, true}};
    for (const auto& f : files)
      if (f.value.empty() && f.required)
        return Status::invalid(loc.at(dt, c.dds(), "security") + ": dds.security." + f.field +
                               ": required when dds.security is set");
    for (const auto& f : files) {
      if (f.value.empty()) continue;
      const std::string where = loc.at(st, sec, f.field) + ": dds.security." + f.field;
      f.resolved = std::filesystem::absolute(out.resolve(f.value)).lexically_normal().string();  // file:// URIs
      if (!std::filesystem::is_regular_file(f.resolved))
        return Status::invalid(where + ": no such file '" + f.resolved + "'");
    }
    if (o.permissions_ca.empty()) o.permissions_ca = o.identity_ca;
    if (!sec.log_file().empty()) o.log_file = std::filesystem::absolute(out.resolve(sec.log_file())).string();
  }
  const auto& g = c.gateway();
  const auto* gt = tree.GetTreeForNested(c.GetDescriptor()->FindFieldByName("gateway"), -1);
  for (int i = 0; i < g.csv_size(); ++i) {
    const auto* t = gt ? gt->GetTreeForNested(g.GetDescriptor()->FindFieldByName("csv"), i) : nullptr;
    const auto& s = g.csv(i);
    const std::string sn = "gateway.csv[" + std::to_string(i) + "]";
    for (const char* f : {"t_sensor", "s_sensor"}) {
      const std::string& v = std::string(f) == "t_sensor" ? s.t_sensor() : s.s_sensor();
      if (!v.empty() && !sensors.count(v))
        return Status::invalid(loc.at(t, s, f) + ": " + sn + "." + f + ": unknown sensor '" + v + "'");
    }
  }
  for (const char* f : {"t_sensor", "s_sensor"}) {
    const std::string& v = std::string(f) == "t_sensor" ? g.sim().t_sensor() : g.sim().s_sensor();
    if (!v.empty() && !sensors.count(v)) {
      const auto* t = gt ? gt->GetTreeForNested(g.GetDescriptor()->FindFieldByName("sim"), -1) : nullptr;
      return Status::invalid(loc.at(t, g.sim(), f) + ": gateway.sim." + f + ": unknown sensor '" + v + "'");
    }
  }
  // Plausibility limits (their own file): checked, then copied into every joint's input guard.
  const Status limits = check_input_limits_config(c, [&](int i, const char* field) {
    const auto* cd = c.GetDescriptor();
    const auto* st = i < 0 ? &tree : tree.GetTreeForNested(cd->FindFieldByName("sensor"), i);
    const pb::Message& owner = i < 0 ? static_cast<const pb::Message&>(c) : c.sensor(i);
    const auto* lt = st ? st->GetTreeForNested(owner.GetDescriptor()->FindFieldByName(i < 0 ? "input_limits" : "limits"), -1) : nullptr;
    return loc.at(lt, i < 0 ? c.input_limits() : c.sensor(i).limits(), field);
  });
  if (!limits) return limits;
  apply_input_limits(out);
  if (Status st = check_between_fields(out, loc, tree); !st) return st;
  return out;
}

Result<LoadedConfig> load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::io(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto dir = std::filesystem::absolute(path).parent_path().string();
  return parse_config(ss.str(), path, dir);
}

}  // namespace jointflow::svc
