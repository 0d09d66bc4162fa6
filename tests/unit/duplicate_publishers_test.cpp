// DuplicatePublishers (services/common/include/jointflow/svc/duplicate_publishers.hpp): how the
// fitter and the fusion tell a second publisher of one sensor / joint from a restarted one.
// Header-only and DDS-free, hence the relative include (unit tests link only jointflow_core).
#include <gtest/gtest.h>

#include "../../services/common/include/jointflow/svc/duplicate_publishers.hpp"

using jointflow::svc::DuplicatePublishers;
using Kind = DuplicatePublishers::Kind;

namespace {
DuplicatePublishers::WriterId writer(std::uint8_t participant) {
  DuplicatePublishers::WriterId w{};
  w[0] = participant;
  w[15] = 3;  // entity id
  return w;
}
constexpr std::int64_t kMs = 1'000'000;
}  // namespace

TEST(DuplicatePublishers, OneWriterIsNeverAConflict) {
  DuplicatePublishers d;
  EXPECT_EQ(d.observe("thigh", writer(1), 0).kind, Kind::First);
  for (int i = 1; i < 1000; ++i) EXPECT_EQ(d.observe("thigh", writer(1), i * 10 * kMs).kind, Kind::Same);
  EXPECT_EQ(d.total_conflicts(), 0u);
}

TEST(DuplicatePublishers, InterleavedWritersAreConflictsLoggedOnce) {
  DuplicatePublishers d;
  d.observe("thigh", writer(1), 0);
  // The first move to writer 2 cannot be told from a restart yet; the move back can.
  const auto t = d.observe("thigh", writer(2), 10 * kMs);
  EXPECT_EQ(t.kind, Kind::Takeover);
  EXPECT_EQ(t.previous, writer(1));
  int first = 0;
  for (int i = 2; i <= 101; ++i) {
    const auto o = d.observe("thigh", writer(i % 2 ? 2 : 1), i * 10 * kMs);
    EXPECT_EQ(o.kind, Kind::Conflict);
    EXPECT_EQ(o.previous, writer(i % 2 ? 1 : 2));
    first += o.first_conflict;
  }
  EXPECT_EQ(first, 1);
  EXPECT_EQ(d.conflicts("thigh"), 100u);
  EXPECT_EQ(d.conflicts("shank"), 0u);
  EXPECT_EQ(d.total_conflicts(), 100u);
  EXPECT_EQ(d.writers("thigh"), 2u);
}

TEST(DuplicatePublishers, KeysAreIndependent) {
  DuplicatePublishers d;
  d.observe("thigh", writer(1), 0);
  EXPECT_EQ(d.observe("shank", writer(2), 1 * kMs).kind, Kind::First);  // other sensor, other gateway
  EXPECT_EQ(d.observe("thigh", writer(1), 2 * kMs).kind, Kind::Same);
  EXPECT_EQ(d.total_conflicts(), 0u);
}

TEST(DuplicatePublishers, RestartsAreTakeovers) {
  // Each restart has a new GUID and the old writer never sends again, however soon it comes.
  DuplicatePublishers d;
  for (int r = 0; r < 5; ++r) {
    const auto o = d.observe("thigh", writer(static_cast<std::uint8_t>(r + 1)), r * 100 * kMs);
    EXPECT_EQ(o.kind, r == 0 ? Kind::First : Kind::Takeover);
    EXPECT_EQ(d.observe("thigh", writer(static_cast<std::uint8_t>(r + 1)), r * 100 * kMs + 10 * kMs).kind, Kind::Same);
  }
  EXPECT_EQ(d.total_conflicts(), 0u);
}

TEST(DuplicatePublishers, BackToAWriterSilentForTheWindowIsATakeover) {
  DuplicatePublishers d;  // window 1 s
  d.observe("thigh", writer(1), 0);
  d.observe("thigh", writer(2), 100 * kMs);
  EXPECT_EQ(d.observe("thigh", writer(1), 1000 * kMs).kind, Kind::Takeover);  // 1.0 s after its last
  d.observe("thigh", writer(2), 1500 * kMs);
  EXPECT_EQ(d.observe("thigh", writer(1), 1999 * kMs).kind, Kind::Conflict);  // 0.999 s after its last
}
