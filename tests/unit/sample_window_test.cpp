// SampleWindow: the ring of derived samples addressed by stream index, allocated in blocks as
// they are first written (sample_window.hpp). It must read back exactly what was appended for
// every available index, across block edges and the wrap, whatever the capacity.
#include <gtest/gtest.h>

#include "jointflow/sample_window.hpp"

namespace jf = jointflow;

namespace {
jf::DerivedSample sample(std::uint64_t i) {
  jf::DerivedSample d;
  d.index = i;
  d.pair.t = 0.001 * static_cast<double>(i);
  d.pair.gyr_t = jf::Vec3(static_cast<double>(i), 1.0, 2.0);
  d.dgyr_s = jf::Vec3(-static_cast<double>(i), 0.5, 0.25);
  return d;
}
}  // namespace

TEST(SampleWindow, ReadsBackEveryAvailableSampleAcrossBlocksAndTheWrap) {
  for (std::size_t cap : {1u, 255u, 256u, 257u, 1000u}) {
    jf::SampleWindow w(cap);
    EXPECT_EQ(w.capacity(), cap);
    for (std::uint64_t i = 0; i < 3 * cap + 7; ++i) {
      w.append(sample(i));
      EXPECT_EQ(w.size_total(), i + 1);
      EXPECT_EQ(w.first_available(), i + 1 > cap ? i + 1 - cap : 0u);
    }
    for (std::uint64_t k = w.first_available(); k < w.size_total(); ++k) {
      ASSERT_EQ(w.at(k).index, k) << "capacity " << cap;
      EXPECT_EQ(w.at(k).pair.gyr_t.x(), static_cast<double>(k));
      EXPECT_EQ(w.at(k).dgyr_s.x(), -static_cast<double>(k));
    }
  }
}

TEST(SampleWindow, UnwrittenSlotsReadAsDefaultAndCopiesAreDeep) {
  jf::SampleWindow w(1000);
  w.append(sample(0));
  w.append(sample(1));
  // Slot 700 lies in a block nothing was written to: a default sample, as the fully allocated
  // ring gave (nothing reads it, but it must not crash).
  EXPECT_EQ(w.at(700).index, 0u);
  EXPECT_EQ(w.at(700).pair.t, 0.0);
  jf::SampleWindow copy = w;
  copy.append(sample(2));
  EXPECT_EQ(copy.size_total(), 3u);
  EXPECT_EQ(w.size_total(), 2u);
  EXPECT_EQ(copy.at(1).pair.gyr_t.x(), 1.0);
  jf::DerivedSample changed = sample(1);
  changed.pair.gyr_t.x() = 42.0;
  copy.append(changed);  // index 1 again: overwrites the copy's slot only
  EXPECT_EQ(copy.at(1).pair.gyr_t.x(), 42.0);
  EXPECT_EQ(w.at(1).pair.gyr_t.x(), 1.0);
  jf::SampleWindow moved = std::move(copy);
  EXPECT_EQ(moved.at(2).index, 2u);
}

// prepare_ahead allocates the block the next 256 samples need, once, and changes nothing that is
// read back: prepared slots read as default samples until written, written ones as written.
TEST(SampleWindow, PreparedBlocksAreAllocatedOnceAndReadAsBefore) {
  jf::SampleWindow w(1000);  // 4 blocks of 256
  for (std::uint64_t i = 0; i < 10; ++i) w.append(sample(i));
  EXPECT_TRUE(w.prepare_ahead());   // block 1 (samples 256-511) for index 10 + 256
  EXPECT_FALSE(w.prepare_ahead());  // already there
  EXPECT_EQ(w.at(300).index, 0u);   // prepared, not written: a default sample
  EXPECT_EQ(w.at(300).pair.t, 0.0);
  for (std::uint64_t i = 10; i < 1200; ++i) {
    w.prepare_ahead();
    w.append(sample(i));
  }
  EXPECT_FALSE(w.prepare_ahead());  // every block exists once the ring has wrapped
  for (std::uint64_t k = w.first_available(); k < w.size_total(); ++k) {
    ASSERT_EQ(w.at(k).index, k);
    EXPECT_EQ(w.at(k).pair.gyr_t.x(), static_cast<double>(k));
  }
}
