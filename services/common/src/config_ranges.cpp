#include "jointflow/svc/config_ranges.hpp"

#include <google/protobuf/descriptor.h>

#include <cstdio>
#include <map>

#include "jointflow/fitter.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/svc/config.hpp"

namespace jointflow::svc {
namespace {

namespace pb = google::protobuf;

// Ranges of the service-only fields. A proto3 scalar left at 0 is "unset" (the default named in
// config.proto) and never reaches these checks; the ranges are for the values someone wrote.
// Why each bound (also in config.proto):
const std::map<std::string, std::vector<ParamRange>>& service_tables() {
  static const std::map<std::string, std::vector<ParamRange>> t = {
      // +-4e18 ns (+-126 years) maps any board clock onto the common clock without int64 overflow
      // of timestamp + offset for timestamps below 5e18 ns.
      {"Sensor", {{"clock_offset_ns", -4e18, 4e18, "ns"}}},
      // domain_id: Fast DDS' port formula limit; discovery_server_id: the server's -i (one octet).
      // live_imu_depth: 8 samples is the shortest burst worth absorbing; 2000 is the profile's depth.
      // live_heartbeat_ms: 5 ms is below any repair worth having; above 1 s a loss is repaired
      // after the angle is long out of date.
      {"DdsConfig", {{"domain_id", 0, 232, ""}, {"discovery_server_id", 0, 255, ""},
                     {"live_imu_depth", 8, 2000, "samples"}, {"live_heartbeat_ms", 5, 1000, "ms"}}},
      // The sensor ranges people use are far below these; above them a limit guards nothing.
      {"InputLimits", {{"max_gyro_rad_s", 1e-6, 1e4, "rad/s"}, {"max_acc_m_s2", 1e-6, 1e5, "m/s^2"}}},
      // As the core's validate(StandingZero) (zero_calibration.cpp).
      {"StandingZeroConfig",
       {{"angle_deg", -360, 360, "deg"},
        {"min_still_s", 1e-3, 60, "s"},
        {"max_gyro", 1e-6, 5, "rad/s"},
        {"max_acc_dev", 1e-6, 20, "m/s^2"}}},
      {"SimSource",
       {{"duration_s", 0.01, 86400, "s"},
        {"rate_hz", 1, 10000, "Hz"},
        {"seed", 0, 1.8446744073709552e19, ""},
        {"standing_s", 0, 3600, "s"},
        {"knee_standing_deg", -360, 360, "deg"}}},
      {"UdpSource", {{"port", 1, 65535, ""}}},
      // Below 0.01x a 100 Hz source sleeps 1 s per sample; above 1000x pacing is meaningless.
      // batch_ticks <= 128: ImuFrame carries at most 128 readings (one sensor x 128 ticks).
      {"GatewayConfig", {{"rate", 0.01, 1000, "x real time"}, {"batch_ticks", 1, 128, "ticks"}}},
      {"LiveConfig",
       {{"stale_after_boundaries", 1, 100000, "boundaries"},
        {"pair_tolerance_ns", 1, 1e9, "ns"},
        {"fitter_strength", 0, 2147483647, ""},
        {"fitter_lease_ms", 20, 10000, "ms"},
        {"sensor_lost_ms", 10, 10000, "ms"}}},
      // max_in_flight <= 2000: the IMU topic's KEEP_LAST depth (deploy/jointflow-qos.xml), so no
      // sample in flight can be overwritten; waits up to 10 min.
      {"LockstepConfig",
       {{"params_wait_ms", 1, 600000, "ms"},
        {"max_in_flight", 1, 2000, "samples"},
        {"consumers_wait_ms", 1, 600000, "ms"},
        {"progress_every", 1, 1000, "samples"},
        {"progress_stall_ms", 1, 600000, "ms"}}},
  };
  return t;
}

bool id_field(const pb::FieldDescriptor* fd) {
  const std::string& m = fd->containing_type()->name();
  return fd->name() == "id" && (m == "Sensor" || m == "Joint");
}

// Ok, or what is wrong with a Sensor / Joint id (the message's path is put in front by the caller).
Status check_id(const std::string& v) {
  // kMaxIdLength: also the bound of the ids in an AngleFrame (idl/jointflow.idl ANGLE_ID_MAX).
  if (v.size() > kMaxIdLength)
    return Status::invalid("must be at most " + std::to_string(kMaxIdLength) + " characters (got " +
                           std::to_string(v.size()) + ")");
  for (char ch : v) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '.' || ch == '-';
    if (!ok) return Status::invalid("may hold only letters, digits, '_', '.' and '-'");
  }
  return Status::ok();
}

double number(const pb::Message& m, const pb::FieldDescriptor* fd) {
  const pb::Reflection* r = m.GetReflection();
  switch (fd->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32: return r->GetInt32(m, fd);
    case pb::FieldDescriptor::CPPTYPE_INT64: return static_cast<double>(r->GetInt64(m, fd));
    case pb::FieldDescriptor::CPPTYPE_UINT32: return r->GetUInt32(m, fd);
    case pb::FieldDescriptor::CPPTYPE_UINT64: return static_cast<double>(r->GetUInt64(m, fd));
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: return r->GetDouble(m, fd);
    case pb::FieldDescriptor::CPPTYPE_FLOAT: return r->GetFloat(m, fd);
    default: return 0.0;
  }
}

class Walker {
 public:
  explicit Walker(const std::string& file) : file_(file) {}

  Status walk(const pb::Message& m, const pb::TextFormat::ParseInfoTree* tree, const std::string& path) {
    std::vector<const pb::FieldDescriptor*> fields;
    m.GetReflection()->ListFields(m, &fields);
    for (const pb::FieldDescriptor* fd : fields) {
      const std::string name = path + fd->name();
      if (fd->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
        const pb::Reflection* r = m.GetReflection();
        if (fd->is_repeated()) {
          for (int i = 0; i < r->FieldSize(m, fd); ++i) {
            const auto* sub = tree ? tree->GetTreeForNested(fd, i) : nullptr;
            if (Status st = walk(r->GetRepeatedMessage(m, fd, i), sub, name + "[" + std::to_string(i) + "]."); !st)
              return st;
          }
        } else {
          const auto* sub = tree ? tree->GetTreeForNested(fd, -1) : nullptr;
          if (Status st = walk(r->GetMessage(m, fd), sub, name + "."); !st) return st;
        }
        continue;
      }
      if (fd->is_repeated()) continue;  // no repeated scalars in the schema
      if (Status st = scalar(m, fd, tree, name); !st) return st;
    }
    return Status::ok();
  }

 private:
  Status scalar(const pb::Message& m, const pb::FieldDescriptor* fd, const pb::TextFormat::ParseInfoTree* tree,
                const std::string& name) const {
    const pb::Reflection* r = m.GetReflection();
    switch (fd->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_BOOL: return Status::ok();
      case pb::FieldDescriptor::CPPTYPE_ENUM: {
        const int v = r->GetEnumValue(m, fd);
        const pb::EnumDescriptor* e = fd->enum_type();
        if (e->FindValueByNumber(v)) return Status::ok();
        std::string names;
        for (int i = 0; i < e->value_count(); ++i) names += (i ? ", " : "") + e->value(i)->name();
        return bad(fd, tree, name + " must be one of " + names + " (got " + std::to_string(v) + ")");
      }
      case pb::FieldDescriptor::CPPTYPE_STRING: {
        const std::string v = r->GetString(m, fd);
        if (id_field(fd)) {
          const Status id_ok = check_id(v);
          return id_ok ? Status::ok() : bad(fd, tree, name + ": " + id_ok.message());
        }
        if (v.size() > 4096)
          return bad(fd, tree, name + ": must be at most 4096 bytes (got " + std::to_string(v.size()) + ")");
        return Status::ok();
      }
      default: break;
    }
    const std::vector<ParamRange>* table = config_ranges(fd->containing_type()->name());
    const ParamRange* range = table ? find_range(*table, fd->name()) : nullptr;
    if (!range) return Status::ok();  // config_ranges_test keeps every numeric field in a table
    const Status in_range = check_range(*range, number(m, fd));
    if (in_range) return Status::ok();
    // check_range names the bare field; the message names the whole path.
    return bad(fd, tree, name.substr(0, name.size() - fd->name().size()) + in_range.message());
  }

  Status bad(const pb::FieldDescriptor* fd, const pb::TextFormat::ParseInfoTree* tree,
             const std::string& what) const {
    std::string where = file_;
    if (tree) {
      const auto loc = tree->GetLocation(fd, -1);
      if (loc.line >= 0) where += ":" + std::to_string(loc.line + 1) + ":" + std::to_string(loc.column + 1);
    }
    return Status::invalid(where + ": " + what);
  }

  const std::string& file_;
};

}  // namespace

const std::vector<ParamRange>* config_ranges(const std::string& message_name) {
  if (message_name == "FitterConfig") return &fitter_param_ranges();
  if (message_name == "FusionConfig") return &fusion_param_ranges();
  if (message_name == "ZeroReferenceConfig") return &zero_reference_ranges();
  const auto& t = service_tables();
  const auto it = t.find(message_name);
  return it == t.end() ? nullptr : &it->second;
}

Status check_config_ranges(const pb::Message& m, const pb::TextFormat::ParseInfoTree* tree,
                           const std::string& file) {
  return Walker(file).walk(m, tree, "");
}

}  // namespace jointflow::svc
