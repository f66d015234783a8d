// Checkpoints: exact round trip, exact continuation of the dynamics, and refusal of every kind
// of damaged or foreign file.
#include <gtest/gtest.h>

#include <cstring>
#include <zlib.h>

#include "sheared_state.hpp"
#include "tmp_dir.hpp"
#include "shearjam/checkpoint.hpp"
#include "shearjam/reorder.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;

using testing_support::slurp;
using testing_support::spit;
using testing_support::TmpDir;

namespace {

// A state from a real sheared rod system, with samples and a trajectory position.
RunState some_state() {
  System s = testing_support::sheared(64, 2.0, 0.8, 1e-3, 300, 0.3);
  RunState st = s.state();
  for (int k = 0; k < 5; ++k) {
    st.samples.emplace_back();
    s.advance(&st.samples.back());
  }
  st.trajectory = {3, 12345, 1280, 256, 45};
  renumber(st.particles, 3.0); // tags, as a renumbered large system has them
  st.wall_seconds = 12.5;
  return st;
}

void expect_same(const RunState& a, const RunState& b) {
  EXPECT_EQ(a.config_toml, b.config_toml);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.box_strain_origin, b.box_strain_origin);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  EXPECT_EQ(a.particles.theta, b.particles.theta);
  EXPECT_EQ(a.particles.R, b.particles.R);
  EXPECT_EQ(a.particles.a, b.particles.a);
  EXPECT_EQ(a.particles.area, b.particles.area);
  EXPECT_EQ(a.particles.I, b.particles.I);
  EXPECT_EQ(a.particles.dI, b.particles.dI);
  EXPECT_EQ(a.particles.type, b.particles.type);
  EXPECT_EQ(a.particles.tag, b.particles.tag);
  EXPECT_EQ(a.Lx, b.Lx);
  EXPECT_EQ(a.Ly, b.Ly);
  EXPECT_EQ(a.L0, b.L0);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.nlist.Lx_ref, b.nlist.Lx_ref);
  EXPECT_EQ(a.nlist.Ly_ref, b.nlist.Ly_ref);
  EXPECT_EQ(a.nlist.built, b.nlist.built);
  EXPECT_EQ(a.nlist.builds, b.nlist.builds);
  EXPECT_EQ(a.nlist.gamma_ref, b.nlist.gamma_ref);
  EXPECT_EQ(a.nlist.dmax, b.nlist.dmax);
  EXPECT_EQ(a.nlist.xr, b.nlist.xr);
  EXPECT_EQ(a.nlist.yr, b.nlist.yr);
  EXPECT_EQ(a.nlist.thr, b.nlist.thr);
  EXPECT_EQ(a.nlist.start, b.nlist.start);
  EXPECT_EQ(a.nlist.nbr, b.nlist.nbr);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(0, std::memcmp(&a.samples[i], &b.samples[i], sizeof(Sample))) << i;
  }
  EXPECT_EQ(a.trajectory.frames, b.trajectory.frames);
  EXPECT_EQ(a.trajectory.file_size, b.trajectory.file_size);
  EXPECT_EQ(a.trajectory.index_entries, b.trajectory.index_entries);
  EXPECT_EQ(a.wall_seconds, b.wall_seconds);
}

// Two systems that should have followed the same trajectory: the same bits everywhere.
void expect_same_dynamics(const System& a, const System& b) {
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  EXPECT_EQ(a.particles.theta, b.particles.theta);
  EXPECT_EQ(a.particles.tag, b.particles.tag);
  EXPECT_EQ(a.box.gamma, b.box.gamma);
  EXPECT_EQ(a.nlist.builds(), b.nlist.builds());
}

void expect_refused(const std::string& path, const std::string& why) {
  try {
    load_checkpoint(path);
    ADD_FAILURE() << "loaded a damaged checkpoint: " << why;
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << e.what();
  }
}

} // namespace

TEST(Checkpoint, RoundTripIsExact) {
  TmpDir d;
  const RunState st = some_state();
  save_checkpoint(d.file("c.bin"), st);
  expect_same(st, load_checkpoint(d.file("c.bin")));
}

// A system restored from a checkpoint continues bit for bit like the one never stopped.
TEST(Checkpoint, ContinuationIsBitForBit) {
  TmpDir d;
  System a = testing_support::sheared(128, 4.0, 0.85, 1e-3, 200, 0.45);
  Config c = a.config;
  save_checkpoint(d.file("c.bin"), a.state());
  for (int k = 0; k < 3000; ++k) a.advance(nullptr); // crosses the offset reset at strain 1/2
  System b(c, load_checkpoint(d.file("c.bin")));
  for (int k = 0; k < 3000; ++k) b.advance(nullptr);
  expect_same_dynamics(a, b);
  EXPECT_GT(a.nlist.builds(), 2u); // the window includes rebuilds
}

// A system of two force blocks (N = 9000 > kBlockParticles, block_split.hpp) continues bit for
// bit too, resumed on another thread count: the split is rebuilt from the restored list, and
// the order of every sum depends on the list alone.
TEST(Checkpoint, ContinuationByBlocksIsBitForBit) {
  TmpDir d;
  System a = testing_support::sheared(9000, 4.0, 0.85, 1e-3, 200, 0.45);
  const Config c = a.config;
  save_checkpoint(d.file("c.bin"), a.state());
  const auto builds0 = a.nlist.builds();
  for (int k = 0; k < 1500; ++k) a.advance(nullptr);
  EXPECT_GT(a.nlist.builds(), builds0); // the window includes rebuilds
  System b(c, load_checkpoint(d.file("c.bin")));
  b.set_threads(2);
  for (int k = 0; k < 1500; ++k) b.advance(nullptr);
  expect_same_dynamics(a, b);
}

// The same with the renumbering of large systems switched on for these 128 particles
// (reorder.hpp): renumberings inside the window, checkpointed in the middle of the sequence
// (the tags travel in the file), and the continuation is still bit for bit.
TEST(Checkpoint, ContinuationWithRenumberingIsBitForBit) {
  TmpDir d;
  System a = testing_support::sheared(128, 4.0, 0.85, 1e-3, 0, 0.45);
  a.reorder_min = 0;
  for (int k = 0; k < 3000; ++k) a.advance(nullptr);
  ASSERT_FALSE(a.particles.tag.empty()) << "no renumbering before the checkpoint";
  const Config c = a.config;
  save_checkpoint(d.file("c.bin"), a.state());
  const std::vector<std::int32_t> tag0 = a.particles.tag;
  const auto builds0 = a.nlist.builds();
  for (int k = 0; k < 6000; ++k) a.advance(nullptr);
  EXPECT_GE(a.nlist.builds() - builds0, kReorderEvery + 1); // renumbered again in the window
  EXPECT_NE(a.particles.tag, tag0);
  System b(c, load_checkpoint(d.file("c.bin")));
  b.reorder_min = 0;
  for (int k = 0; k < 6000; ++k) b.advance(nullptr);
  expect_same_dynamics(a, b);
}

// A version-2 checkpoint (before tags) is still read, as the identity numbering.
// Files of formats 2 (no tags) and 3 (no rectangular box) are read: a square box that never
// changed (Ly = Lx, the list's box that one, no box origin).
void rewrite_as(std::string& f, std::uint32_t version, std::size_t drop) {
  f.resize(f.size() - drop);
  const std::uint64_t size = f.size() - 24;
  std::memcpy(&f[8], &version, 4);
  std::memcpy(&f[16], &size, 8);
  const auto crc = static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(f.data() + 24), static_cast<uInt>(size)));
  std::memcpy(&f[12], &crc, 4);
}

TEST(Checkpoint, ReadsVersions2And3) {
  TmpDir d;
  RunState st = some_state();
  st.L0 = 0.0; // what an old file implies
  ASSERT_EQ(st.Lx, st.Ly);
  ASSERT_EQ(st.nlist.Lx_ref, st.Lx);
  save_checkpoint(d.file("c.bin"), st);
  std::string f3 = slurp(d.file("c.bin"));
  rewrite_as(f3, 3, 4 * sizeof(double)); // Ly, L0, Lx_ref, Ly_ref
  spit(d.file("v3.bin"), f3);
  expect_same(st, load_checkpoint(d.file("v3.bin")));
  st.particles.tag.clear();
  save_checkpoint(d.file("c.bin"), st);
  std::string f2 = slurp(d.file("c.bin"));
  rewrite_as(f2, 2, 4 * sizeof(double) + 8); // and the (empty) tag vector's length
  spit(d.file("v2.bin"), f2);
  expect_same(st, load_checkpoint(d.file("v2.bin")));
}

TEST(Checkpoint, KeepsThePreviousOne) {
  TmpDir d;
  RunState st = some_state();
  save_checkpoint(d.file("c.bin"), st);
  const std::string first = slurp(d.file("c.bin"));
  st.step += 1;
  save_checkpoint(d.file("c.bin"), st);
  EXPECT_EQ(slurp(d.file("c.bin.prev")), first);
  EXPECT_EQ(load_checkpoint(d.file("c.bin")).step, st.step);
}

TEST(Checkpoint, RefusesTruncated) {
  TmpDir d;
  save_checkpoint(d.file("c.bin"), some_state());
  const std::string good = slurp(d.file("c.bin"));
  for (std::size_t len : {std::size_t{0}, std::size_t{7}, std::size_t{23}, std::size_t{24},
                          good.size() / 2, good.size() - 1}) {
    spit(d.file("t.bin"), good.substr(0, len));
    expect_refused(d.file("t.bin"), "truncated to " + std::to_string(len));
  }
}

TEST(Checkpoint, RefusesBitFlips) {
  TmpDir d;
  save_checkpoint(d.file("c.bin"), some_state());
  const std::string good = slurp(d.file("c.bin"));
  // magic, version, crc, length, and positions spread over the payload
  for (std::size_t pos : {std::size_t{0}, std::size_t{9}, std::size_t{13}, std::size_t{17},
                          std::size_t{30}, good.size() / 3, good.size() / 2, good.size() - 1}) {
    std::string bad = good;
    bad[pos] = static_cast<char>(bad[pos] ^ 0x10);
    spit(d.file("f.bin"), bad);
    expect_refused(d.file("f.bin"), "bit flip at " + std::to_string(pos));
  }
}

TEST(Checkpoint, RefusesOtherVersionsAndForeignFiles) {
  TmpDir d;
  save_checkpoint(d.file("c.bin"), some_state());
  std::string v2 = slurp(d.file("c.bin"));
  const std::uint32_t other = kCheckpointVersion + 1;
  std::memcpy(&v2[8], &other, 4);
  spit(d.file("v.bin"), v2);
  try {
    load_checkpoint(d.file("v.bin"));
    ADD_FAILURE() << "loaded another format version";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("format version " + std::to_string(other)), std::string::npos) << e.what();
  }
  spit(d.file("text.bin"), "[system]\nN = 64\n");
  expect_refused(d.file("text.bin"), "a TOML file");
  spit(d.file("zeros.bin"), std::string(4096, '\0'));
  expect_refused(d.file("zeros.bin"), "zeros");
  EXPECT_THROW(load_checkpoint(d.file("missing.bin")), CheckpointError);
}
