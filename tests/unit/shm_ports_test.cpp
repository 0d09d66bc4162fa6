// The choice of a participant id whose shared-memory ports no killed process left behind
// (services/common/include/jointflow/svc/shm_ports.hpp), and the lock-file probe behind it.
#include "jointflow/svc/shm_ports.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

namespace {

using jointflow::svc::choose_participant_id;
using jointflow::svc::RtpsPortRule;
using jointflow::svc::shm_port_state;
using jointflow::svc::ShmPortState;

TEST(RtpsPortRule, FastDdsDefaults) {
  const RtpsPortRule r;
  EXPECT_EQ(r.meta_port(0, 0), 7410u);
  EXPECT_EQ(r.user_port(0, 0), 7411u);
  EXPECT_EQ(r.user_port(4, 1), 7400u + 1000u + 11u + 2u);  // domain 4, participant 1: 8413
}

TEST(ChooseParticipantId, LowestIdWithBothPortsAbsent) {
  const RtpsPortRule r;
  std::map<std::uint32_t, ShmPortState> files{{r.user_port(4, 0), ShmPortState::Live},
                                              {r.user_port(4, 1), ShmPortState::LeftBehind},
                                              {r.meta_port(4, 2), ShmPortState::Live}};
  const auto state = [&](std::uint32_t p) { return files.count(p) ? files[p] : ShmPortState::Absent; };
  const auto c = choose_participant_id(4, r, 32, state);
  EXPECT_EQ(c.id, 3);
  ASSERT_EQ(c.left_behind.size(), 1u);
  EXPECT_EQ(c.left_behind[0], r.user_port(4, 1));
}

TEST(ChooseParticipantId, NoPortsInUseGivesZero) {
  const auto c = choose_participant_id(0, RtpsPortRule{}, 4, [](std::uint32_t) { return ShmPortState::Absent; });
  EXPECT_EQ(c.id, 0);
  EXPECT_TRUE(c.left_behind.empty());
}

TEST(ChooseParticipantId, NoneFreeBelowTheLimit) {
  const auto c = choose_participant_id(0, RtpsPortRule{}, 4, [](std::uint32_t p) {
    return p % 2 ? ShmPortState::LeftBehind : ShmPortState::Absent;  // every user-data port
  });
  EXPECT_EQ(c.id, -1);
  EXPECT_EQ(c.left_behind.size(), 4u);
}

class ShmPortStateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/jf-shm-ports-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string lock_file(std::uint32_t port) const { return dir_ + "/fastrtps_port" + std::to_string(port) + "_el"; }
  std::string dir_;
};

TEST_F(ShmPortStateTest, AbsentLiveAndLeftBehind) {
  EXPECT_EQ(shm_port_state(dir_, 8411), ShmPortState::Absent);
  // A live reader holds the lock (another open file description, as another process would).
  const int fd = ::open(lock_file(8411).c_str(), O_CREAT | O_RDONLY, 0666);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(shm_port_state(dir_, 8411), ShmPortState::Live);
  // Its process dies: the file stays, the lock goes.
  ::close(fd);
  EXPECT_EQ(shm_port_state(dir_, 8411), ShmPortState::LeftBehind);
  // The probe neither removed nor kept the file locked.
  EXPECT_TRUE(std::filesystem::exists(lock_file(8411)));
  EXPECT_EQ(shm_port_state(dir_, 8411), ShmPortState::LeftBehind);
  EXPECT_EQ(shm_port_state(dir_, 8413), ShmPortState::Absent);
}

}  // namespace
