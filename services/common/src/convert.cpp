#include "jointflow/svc/convert.hpp"

namespace jointflow::svc {
namespace {
void put(const Vec3& v, std::array<double, 3>& a) { a = {v.x(), v.y(), v.z()}; }
Vec3 get(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
}  // namespace

void to_msg(const ParamsUpdate& u, msg::JointParameters& m) {
  m.version(u.version);
  m.boundary_index(u.boundary_index);
  m.boundary_sample(u.boundary_sample);
  m.window_index(u.window_index);
  m.kind(static_cast<uint8_t>(u.kind));
  m.status(static_cast<uint8_t>(u.status));
  m.has_params(u.has_params);
  put(u.params.j_t, m.j_t());
  put(u.params.j_s, m.j_s());
  put(u.params.o_t, m.o_t());
  put(u.params.o_s, m.o_s());
  m.fit_first_sample(u.fit_first_sample);
  m.fit_last_sample(u.fit_last_sample);
  m.t_begin(u.t_begin);
  m.t_end(u.t_end);
  m.cost_j(u.cost_j);
  m.cost_o(u.cost_o);
  m.slip_sample(u.slip_sample);
  m.axis_info(u.axis_info);
  m.note(u.note);
}

ParamsUpdate from_msg(const msg::JointParameters& m) {
  ParamsUpdate u;
  u.version = m.version();
  u.boundary_index = m.boundary_index();
  u.boundary_sample = m.boundary_sample();
  u.window_index = m.window_index();
  u.kind = static_cast<BoundaryKind>(m.kind());
  u.status = static_cast<FitStatus>(m.status());
  u.has_params = m.has_params();
  u.params.j_t = get(m.j_t());
  u.params.j_s = get(m.j_s());
  u.params.o_t = get(m.o_t());
  u.params.o_s = get(m.o_s());
  u.fit_first_sample = m.fit_first_sample();
  u.fit_last_sample = m.fit_last_sample();
  u.t_begin = m.t_begin();
  u.t_end = m.t_end();
  u.cost_j = m.cost_j();
  u.cost_o = m.cost_o();
  u.slip_sample = m.slip_sample();
  u.axis_info = m.axis_info();
  u.note = m.note();
  return u;
}

void to_msg(const AngleOutput& a, msg::JointAngle& m) {
  m.index(a.index);
  m.time_s(a.t);
  m.angle(a.angle);
  m.angle_gyro(a.angle_gyro);
  m.angle_acc(a.angle_acc);
  m.params_version(a.params_version);
  m.status(static_cast<uint8_t>(a.status));
  m.zero_source(static_cast<uint8_t>(a.zero_source));
  m.angle_sigma(a.sigma);
  m.lost_sensors(a.lost_sensors);
}

}  // namespace jointflow::svc
