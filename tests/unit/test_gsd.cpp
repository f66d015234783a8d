// GSD writer and reader: exact round trip through the double-precision log chunks, the HOOMD
// chunks' conventions, index growth, cutting a file back to a checkpointed state.
#include <gtest/gtest.h>


#include "sheared_state.hpp"
#include "tmp_dir.hpp"
#include "shearjam/gsd.hpp"

using namespace shearjam;

using testing_support::slurp;
using testing_support::TmpDir;

namespace {

GsdFrame frame_at(System& s, int steps) {
  for (int k = 0; k < steps; ++k) s.advance(nullptr);
  return make_frame(s.particles, s.box, static_cast<std::uint64_t>(s.step), s.strain());
}

} // namespace

TEST(Gsd, RoundTripIsExact) {
  TmpDir d;
  System s = testing_support::sheared(64, 2.0, 0.8, 1e-3, 100, 0.3);
  const GsdFrame f = frame_at(s, 10);
  write_gsd_snapshot(d.file("one.gsd"), f);
  const GsdFrame g = read_gsd_frame(d.file("one.gsd"));
  EXPECT_EQ(g.step, f.step);
  EXPECT_EQ(g.strain, f.strain);
  EXPECT_EQ(g.L, f.L);
  EXPECT_EQ(g.gamma, f.gamma);
  EXPECT_EQ(g.x, f.x);
  EXPECT_EQ(g.y, f.y);
  EXPECT_EQ(g.theta, f.theta);
  EXPECT_EQ(g.type, f.type);
  EXPECT_EQ(g.type_R, f.type_R);
  EXPECT_EQ(g.type_a, f.type_a);
  ASSERT_EQ(g.type_R.size(), 2u);
  EXPECT_EQ(g.type_R[0], 0.5);
  EXPECT_EQ(g.type_a[1], 2.0 * 0.7);
}

TEST(Gsd, ManyFramesGrowTheIndex) {
  TmpDir d;
  System s = testing_support::sheared(32, 1.0, 0.7, 1e-2, 10);
  GsdWriter w = GsdWriter::create(d.file("t.gsd"));
  std::vector<GsdFrame> frames;
  for (int k = 0; k < 40; ++k) { // 40 frames x 15 chunks > the initial 256 index entries
    frames.push_back(frame_at(s, 5));
    w.append(frames.back());
  }
  w.close();
  ASSERT_EQ(gsd_frame_count(d.file("t.gsd")), 40u);
  for (int k : {0, 17, 39}) {
    const GsdFrame g = read_gsd_frame(d.file("t.gsd"), k);
    EXPECT_EQ(g.step, frames[k].step);
    EXPECT_EQ(g.x, frames[k].x);
    EXPECT_EQ(g.theta, frames[k].theta);
  }
}

// Cutting a trajectory back to a recorded state and appending again gives the same bytes as
// never having written the dropped frames (this is what an exact resume relies on).
TEST(Gsd, ResumeCutsBackExactly) {
  TmpDir d;
  System s = testing_support::sheared(32, 1.0, 0.7, 1e-2, 10);
  std::vector<GsdFrame> frames;
  for (int k = 0; k < 30; ++k) frames.push_back(frame_at(s, 3));
  GsdWriter ref = GsdWriter::create(d.file("ref.gsd"));
  for (const auto& f : frames) ref.append(f);
  ref.close();

  GsdWriter w = GsdWriter::create(d.file("cut.gsd"));
  for (int k = 0; k < 12; ++k) w.append(frames[k]);
  const GsdFileState at12 = w.state();
  for (int k = 12; k < 25; ++k) w.append(frames[k]); // these get dropped (and grow the index)
  w.close();
  GsdWriter r = GsdWriter::resume(d.file("cut.gsd"), at12);
  EXPECT_EQ(gsd_frame_count(d.file("cut.gsd")), 12u);
  for (int k = 12; k < 30; ++k) r.append(frames[k]);
  r.close();
  EXPECT_EQ(slurp(d.file("cut.gsd")), slurp(d.file("ref.gsd")));
}

TEST(Gsd, RefusesDamagedFiles) {
  TmpDir d;
  std::ofstream(d.file("text.gsd")) << "not a gsd file at all, but long enough to hold a header"
                                    << std::string(300, 'x');
  EXPECT_THROW(read_gsd_frame(d.file("text.gsd")), GsdError);
  System s = testing_support::sheared(32, 1.0, 0.7, 1e-2, 10);
  write_gsd_snapshot(d.file("ok.gsd"), frame_at(s, 1));
  const std::string good = slurp(d.file("ok.gsd"));
  std::ofstream(d.file("short.gsd"), std::ios::binary) << good.substr(0, good.size() / 2);
  EXPECT_THROW(read_gsd_frame(d.file("short.gsd")), GsdError);
  EXPECT_THROW(read_gsd_frame(d.file("missing.gsd")), GsdError);
}
