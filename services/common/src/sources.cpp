#include "jointflow/svc/sources.hpp"
#include "jointflow/svc/input_limits_config.hpp"

#include <algorithm>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jointflow::svc {
namespace {

std::array<double, 6> pack(const Vec3& g, const Vec3& a) {
  return {g.x(), g.y(), g.z(), a.x(), a.y(), a.z()};
}

Status add_pair(SourceTable& tab, const std::vector<ImuPairSample>& s, const std::string& t_sensor,
                const std::string& s_sensor, const std::string& what) {
  if (tab.t.empty()) {
    for (const auto& x : s) tab.t.push_back(x.t);
  } else if (s.size() != tab.t.size()) {
    return Status::data(what + ": " + std::to_string(s.size()) + " rows, the first source has " +
                        std::to_string(tab.t.size()) + " (files are aligned by row)");
  }
  for (const auto& [id, is_t] : {std::pair{t_sensor, true}, std::pair{s_sensor, false}}) {
    if (id.empty()) continue;
    if (std::find(tab.sensors.begin(), tab.sensors.end(), id) != tab.sensors.end())
      return Status::invalid(what + ": sensor '" + id + "' already comes from another source");
    std::vector<std::array<double, 6>> col;
    col.reserve(s.size());
    for (const auto& x : s) col.push_back(is_t ? pack(x.gyr_t, x.acc_t) : pack(x.gyr_s, x.acc_s));
    tab.sensors.push_back(id);
    tab.data.push_back(std::move(col));
  }
  return Status::ok();
}

config::CsvSource cli_entry(const SourceOverrides& o) {
  config::CsvSource c;
  c.set_gyro_unit(o.gyro_unit);
  c.set_acc_unit(o.acc_unit);
  c.set_time_unit(o.time_unit);
  c.set_columns(o.columns);
  c.set_delimiter(o.delimiter);
  c.set_decimal(o.decimal);
  return c;
}

// The reading options of one CSV source, from its config entry or the command line (--csv with
// --gyro-unit etc.); messages then name what the user wrote.
Status csv_read_options(const config::CsvSource& c, bool from_cli, const std::string& entry,
                        io::CsvReadOptions& ro) {
  auto bad = [&](const char* field, const char* cli, const std::string& v, const char* allowed) {
    return Status::invalid((from_cli ? std::string(cli) : entry + ": " + field) + " '" + v +
                           "' is not one of " + allowed);
  };
  if (!c.gyro_unit().empty() && !io::parse_gyro_unit(c.gyro_unit(), ro.gyro_unit))
    return bad("gyro_unit", "--gyro-unit", c.gyro_unit(), "rad/s, deg/s");
  if (!c.acc_unit().empty() && !io::parse_acc_unit(c.acc_unit(), ro.acc_unit))
    return bad("acc_unit", "--acc-unit", c.acc_unit(), "m/s2, g");
  if (!c.time_unit().empty() && !io::parse_time_unit(c.time_unit(), ro.time_unit))
    return bad("time_unit", "--time-unit", c.time_unit(), "s, ms, us, ns");
  if (!c.delimiter().empty() && !io::parse_delimiter(c.delimiter(), ro.delimiter))
    return bad("delimiter", "--delimiter", c.delimiter(), "',', ';', tab, auto");
  if (!c.decimal().empty() && !io::parse_decimal(c.decimal(), ro.decimal_comma))
    return bad("decimal", "--decimal", c.decimal(), "'.', ',', auto");
  if (!c.columns().empty()) {
    auto map = io::parse_column_map(c.columns());
    if (!map) return Status::invalid((from_cli ? std::string("--columns") : entry + ": columns") + ": " + map.status().message());
    ro.columns = *map;
  }
  if (!from_cli) {
    // Messages say what to write in the config, not a command-line option the gateway
    // only has for --csv.
    const std::string at = " in " + entry;
    ro.names.gyro_unit = "gyro_unit: \"%s\"" + at;
    ro.names.acc_unit = "acc_unit: \"%s\"" + at;
    ro.names.time_unit = "time_unit: \"%s\"" + at;
    ro.names.columns = "columns: \"%s\"" + at;
    ro.names.delimiter = "delimiter: \"%s\"" + at;
    ro.names.decimal = "decimal: \"%s\"" + at;
  }
  ro.names.no_unit_check.clear();  // the gateway always checks units
  return Status::ok();
}

}  // namespace

Result<SourceTable> load_replay_source(const LoadedConfig& cfg, const SourceOverrides& o) {
  SourceTable tab;
  const auto& g = cfg.pb.gateway();
  const auto& j0 = cfg.joints.front();
  const bool use_sim = o.sim || (o.csv.empty() && g.source() == config::GatewayConfig::SOURCE_SIM);
  if (use_sim) {
    sim::SimParams sp;
    if (g.sim().duration_s() > 0) sp.duration_s = g.sim().duration_s();
    if (g.sim().rate_hz() > 0) sp.rate_hz = g.sim().rate_hz();
    if (g.sim().seed() > 0) sp.seed = g.sim().seed();
    if (o.sim_duration_s > 0) sp.duration_s = o.sim_duration_s;
    if (o.sim_rate_hz > 0) sp.rate_hz = o.sim_rate_hz;
    if (o.sim_seed >= 0) sp.seed = static_cast<std::uint64_t>(o.sim_seed);
    sp.standing_s = o.sim_standing_s >= 0 ? o.sim_standing_s : g.sim().standing_s();
    if (g.sim().has_knee_standing_deg()) sp.knee_standing_deg = g.sim().knee_standing_deg();
    if (Status v = sim::validate(sp); !v) return Status::invalid("gateway.sim: " + v.message());
    auto r = sim::simulate(sp);
    if (!r) return r.status();
    const std::string ts = g.sim().t_sensor().empty() ? j0.proximal : g.sim().t_sensor();
    const std::string ss = g.sim().s_sensor().empty() ? j0.distal : g.sim().s_sensor();
    auto st = add_pair(tab, r->samples, ts, ss, "simulator");
    if (!st) return st;
    return tab;
  }
  std::vector<config::CsvSource> files(g.csv().begin(), g.csv().end());
  if (!o.csv.empty()) {
    config::CsvSource c;
    c.set_path(o.csv);  // given on the command line: relative to the working directory
    c.set_t_sensor(j0.proximal);
    c.set_s_sensor(j0.distal);
    files = {c};
  }
  if (files.empty()) return Status::invalid(cfg.path + ": gateway.csv: no CSV source configured (or pass --csv / --sim)");
  for (std::size_t i = 0; i < files.size(); ++i) {
    const auto path = o.csv.empty() ? cfg.resolve(files[i].path()) : files[i].path();
    io::CsvReadOptions ro;  // the sensors' plausibility limits: implausible rows are dropped
    const std::string entry = cfg.path + ": gateway.csv[" + std::to_string(i) + "]";
    if (Status s = csv_read_options(o.csv.empty() ? files[i] : cli_entry(o), !o.csv.empty(), entry, ro); !s) return s;
    ro.limits_t = sensor_input_limits(cfg.pb, files[i].t_sensor());
    ro.limits_s = sensor_input_limits(cfg.pb, files[i].s_sensor());
    auto rec = io::read_interchange_csv(path, ro);
    if (!rec) return rec.status();
    for (auto& w : rec->warnings) tab.warnings.push_back(w);
    if (rec->rejected.total() > 0) {
      tab.rejected_rows += rec->rejected.total();
      tab.rejected_detail += (tab.rejected_detail.empty() ? "" : "; ") + path + ": " +
                             rec->rejected.describe(files[i].t_sensor(), files[i].s_sensor());
    }
    auto st = add_pair(tab, rec->samples, files[i].t_sensor(), files[i].s_sensor(), path);
    if (!st) return st;
  }
  return tab;
}

}  // namespace jointflow::svc
