// Core structs <-> DDS messages (services/common convert): a ParamsUpdate sent by the fitter comes
// out of the fusion's reader field for field and bit for bit, through the real CDR encoding; a
// fusion AngleOutput lands in the right JointAngle fields. docs/ARCHITECTURE.md claims
// `from_msg(to_msg(u)) == u`: this is that claim's test (it failed while axis_info was dropped).
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "jointflow/svc/convert.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Msg>
Msg through_cdr(const Msg& m) {
  eprosima::fastcdr::FastBuffer buf;
  eprosima::fastcdr::Cdr out(buf);
  m.serialize(out);
  eprosima::fastcdr::FastBuffer in_buf(buf.getBuffer(), out.getSerializedDataLength());
  eprosima::fastcdr::Cdr in(in_buf);
  Msg back;
  back.deserialize(in);
  return back;
}

// Every field different from its default and from the others, doubles that are not short
// decimals (their bits must survive), a negative zero and a subnormal.
ParamsUpdate distinct_update() {
  ParamsUpdate u;
  u.version = 7;
  u.boundary_index = 11;
  u.boundary_sample = 274;
  u.window_index = 3;
  u.kind = BoundaryKind::Check;
  u.status = FitStatus::SlipRefit;
  u.has_params = true;
  u.params.j_t = {1.0 / 3.0, -2.0 / 7.0, 0.1};
  u.params.j_s = {-0.0, 5e-324, 0.9};
  u.params.o_t = {0.01 + 1e-17, -0.2, 0.3};
  u.params.o_s = {-0.04, 0.05, -1.0 / 9.0};
  u.fit_first_sample = 25;
  u.fit_last_sample = 249;
  u.t_begin = 0.25;
  u.t_end = 2.4900000000000002;
  u.cost_j = 0.0123456789;
  u.cost_o = 0.98765;
  u.axis_info = 1.5e-3;
  u.slip_sample = 180;
  u.note = "slip at 1.8 s; refitted on 70 samples";
  return u;
}

void expect_vec_bits(const Vec3& a, const Vec3& b, const char* what) {
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << what << "[" << i << "]";
}

}  // namespace

TEST(ConvertParams, EveryFieldSurvivesTheWireBitForBit) {
  const ParamsUpdate u = distinct_update();
  msg::JointParameters m;
  to_msg(u, m);
  const ParamsUpdate b = from_msg(through_cdr(m));
  EXPECT_EQ(b.version, u.version);
  EXPECT_EQ(b.boundary_index, u.boundary_index);
  EXPECT_EQ(b.boundary_sample, u.boundary_sample);
  EXPECT_EQ(b.window_index, u.window_index);
  EXPECT_EQ(b.kind, u.kind);
  EXPECT_EQ(b.status, u.status);
  EXPECT_EQ(b.has_params, u.has_params);
  expect_vec_bits(b.params.j_t, u.params.j_t, "j_t");
  expect_vec_bits(b.params.j_s, u.params.j_s, "j_s");
  expect_vec_bits(b.params.o_t, u.params.o_t, "o_t");
  expect_vec_bits(b.params.o_s, u.params.o_s, "o_s");
  EXPECT_EQ(b.fit_first_sample, u.fit_first_sample);
  EXPECT_EQ(b.fit_last_sample, u.fit_last_sample);
  EXPECT_TRUE(same_bits(b.t_begin, u.t_begin));
  EXPECT_TRUE(same_bits(b.t_end, u.t_end));
  EXPECT_TRUE(same_bits(b.cost_j, u.cost_j));
  EXPECT_TRUE(same_bits(b.cost_o, u.cost_o));
  EXPECT_TRUE(same_bits(b.axis_info, u.axis_info));
  EXPECT_EQ(b.slip_sample, u.slip_sample);
  EXPECT_EQ(b.note, u.note);
}

// A field added to ParamsUpdate must be carried by to_msg/from_msg (and this test) too: the size
// check makes the addition visible here. x86-64 / aarch64 layout.
TEST(ConvertParams, ParamsUpdateHasTheFieldsThisTestChecks) {
  EXPECT_EQ(sizeof(ParamsUpdate), 4 * 8 + 8 + 12 * 8 + 2 * 8 + 5 * 8 + 8 + sizeof(std::string))
      << "ParamsUpdate changed: carry the new field in services/common/src/convert.cpp, "
         "idl/jointflow.idl, idl/recording.proto (clients/record/src/dds_proto.cpp) and here";
}

TEST(ConvertParams, NanParametersStayNan) {
  ParamsUpdate u;  // a NaN component (a failed fit's) is carried as NaN, not as some number
  u.params.j_t = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  msg::JointParameters m;
  to_msg(u, m);
  EXPECT_TRUE(std::isnan(from_msg(through_cdr(m)).params.j_t.x()));
}

TEST(ConvertAngle, EveryFieldLandsInItsMessageField) {
  AngleOutput a;
  a.index = 4242;
  a.t = 42.42 + 1e-15;
  a.angle = 0.7;
  a.angle_gyro = 0.69;
  a.angle_acc = -1.0 / 3.0;
  a.sigma = 0.0031;
  a.params_version = 9;
  a.status = AngleStatus::SensorLost;
  a.zero_source = ZeroSource::Standing;
  a.lost_sensors = "thigh+shank";
  msg::JointAngle m;
  to_msg(a, m);
  const msg::JointAngle b = through_cdr(m);
  EXPECT_EQ(b.index(), a.index);
  EXPECT_TRUE(same_bits(b.time_s(), a.t));
  EXPECT_TRUE(same_bits(b.angle(), a.angle));
  EXPECT_TRUE(same_bits(b.angle_gyro(), a.angle_gyro));
  EXPECT_TRUE(same_bits(b.angle_acc(), a.angle_acc));
  EXPECT_TRUE(same_bits(b.angle_sigma(), a.sigma));
  EXPECT_EQ(b.params_version(), a.params_version);
  EXPECT_EQ(b.status(), static_cast<std::uint8_t>(a.status));
  EXPECT_EQ(b.zero_source(), static_cast<std::uint8_t>(a.zero_source));
  EXPECT_EQ(b.lost_sensors(), a.lost_sensors);
}
