// CSV files of the simulator's ground truth and events (layouts in sim/simulate.hpp).
// The IMU data itself goes through io::write_interchange_csv, not through here.
#include <cstdio>
#include <memory>

#include "jointflow/sim/simulate.hpp"

namespace jointflow::sim {

namespace {
using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File open_for_writing(const std::string& path) { return File(std::fopen(path.c_str(), "w"), &std::fclose); }

Status finish(File f, const std::string& path) {
  const bool write_error = std::ferror(f.get()) != 0;
  const bool close_error = std::fclose(f.release()) != 0;
  if (write_error || close_error) return Status::io(path + ": write failed");
  return Status::ok();
}
}  // namespace

Status write_truth_csv(const std::string& path, const SimResult& r) {
  if (r.truth.size() != r.samples.size() || r.angle_deg.size() != r.samples.size())
    return Status::invalid(path + ": SimResult truth and samples differ in length");
  File f = open_for_writing(path);
  if (!f) return Status::io(path + ": cannot open for writing");
  std::fputs("t,j_t_x,j_t_y,j_t_z,j_s_x,j_s_y,j_s_z,o_t_x,o_t_y,o_t_z,o_s_x,o_s_y,o_s_z,angle_deg\n",
             f.get());
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const JointParams& jp = r.truth[k];
    std::fprintf(f.get(),
                 "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                 r.samples[k].t, jp.j_t.x(), jp.j_t.y(), jp.j_t.z(), jp.j_s.x(), jp.j_s.y(),
                 jp.j_s.z(), jp.o_t.x(), jp.o_t.y(), jp.o_t.z(), jp.o_s.x(), jp.o_s.y(), jp.o_s.z(),
                 r.angle_deg[k]);
  }
  return finish(std::move(f), path);
}

Status write_events_csv(const std::string& path, const SimResult& r) {
  File f = open_for_writing(path);
  if (!f) return Status::io(path + ": cannot open for writing");
  std::fputs("kind,sensor,t_start_s,t_end_s,angle_deg\n", f.get());
  for (const SimEvent& e : r.events) {
    std::fprintf(f.get(), "%s,%s,%.9g,%.9g,%.9g\n", kind_name(e.kind),
                 e.kind == SimEvent::Kind::Slip ? sensor_name(e.sensor) : "", e.t_start_s,
                 e.t_end_s, e.angle_deg);
  }
  return finish(std::move(f), path);
}

}  // namespace jointflow::sim
