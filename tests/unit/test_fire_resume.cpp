// A minimisation interrupted in the middle continues exactly: FIRE resumed from the state it
// reported (FireParams::on_progress) with a fresh neighbour list ends bit for bit where the
// uninterrupted one ends, and so does the quasistatic protocol resumed inside one of its
// minimisations (MinimisationHooks) — what `shearjam jam` checkpoints, so that no
// minimisation starts again on --resume.
#include <gtest/gtest.h>

#include <csignal>
#include <optional>

#include "shearjam/compression.hpp"
#include "shearjam/endpoint_contact.hpp"
#include "shearjam/fire.hpp"
#include "shearjam/init.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;

namespace {

// A random overlapping start: N particles at phi 0.80 (rods: the endpoint law, as jam uses).
struct Start {
  Particles p;
  Box box;
  FireParams fp;
  Start(double alpha, int n) : p(make_bidisperse(static_cast<std::size_t>(n), alpha, 1.4)) {
    box.set_square(box_length_for(p, 0.80));
    place_random(p, box, 11, kPlacementGap);
    if (alpha > 0.0) {
      fp.law = MinimiserLaw::Endpoints;
      fp.dt_max = kEndpointDtMax;
    }
    fp.force_tol = 1e-12;
  }
};

void expect_same(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << i;
    EXPECT_EQ(a.y[i], b.y[i]) << i;
    EXPECT_EQ(a.theta[i], b.theta[i]) << i;
  }
}

} // namespace

// Stopped at iteration 200 (and, separately, resumed from the periodic report at 200 without
// a stop), for disks and for rods: the same final configuration, iteration count, energy and
// residual as without the interruption.
TEST(FireResume, MinimisationContinuesBitForBit) {
  for (const double alpha : {0.0, 1.0}) {
    SCOPED_TRACE(alpha);
    Start ref(alpha, 64);
    NeighborList nl_ref(default_skin(alpha));
    ForceField f;
    const FireResult r_ref = fire_minimize(ref.p, ref.box, nl_ref, 0.0, f, ref.fp);
    ASSERT_TRUE(r_ref.converged);
    ASSERT_GT(r_ref.iterations, 400); // stopped well inside it

    Start cut(alpha, 64);
    volatile std::sig_atomic_t stop = 0;
    std::optional<FireProgress> periodic, at_stop;
    std::optional<Particles> p_periodic, p_stop;
    FireParams fp = cut.fp;
    fp.stop = &stop;
    fp.progress_every = 200;
    fp.on_progress = [&](const FireProgress& m) {
      if (!periodic) {
        periodic = m;
        p_periodic = cut.p;
        stop = 1;
      } else {
        at_stop = m;
        p_stop = cut.p;
      }
    };
    NeighborList nl_cut(default_skin(alpha));
    ASSERT_TRUE(fire_minimize(cut.p, cut.box, nl_cut, 0.0, f, fp).stopped);
    ASSERT_TRUE(periodic && at_stop);
    EXPECT_EQ(periodic->it, 200);
    EXPECT_EQ(at_stop->it, 200);
    EXPECT_EQ(at_stop->vx, periodic->vx);
    EXPECT_EQ(at_stop->dt, periodic->dt);

    for (const auto* from : {&*periodic, &*at_stop}) {
      Particles p = from == &*periodic ? *p_periodic : *p_stop;
      FireParams fr = cut.fp;
      fr.resume = from;
      NeighborList fresh(default_skin(alpha)); // built anew at the resumed positions
      const FireResult r = fire_minimize(p, cut.box, fresh, 0.0, f, fr);
      EXPECT_EQ(r.iterations, r_ref.iterations);
      EXPECT_EQ(r.energy, r_ref.energy);
      EXPECT_EQ(r.max_force, r_ref.max_force);
      expect_same(p, ref.p);
    }
  }
}

// The quasistatic protocol (disks, N = 64, to jamming) stopped inside the minimisation of its
// 5th compression step and resumed from what on_progress reported: the same jammed packing
// and the same protocol state, bit for bit; a FIRE state without a minimisation in progress
// is refused.
TEST(FireResume, QuasistaticResumesInsideAMinimisation) {
  Particles p0 = make_bidisperse(64, 0.0, 1.4);
  JamConfig jc;
  jc.phi_init = 0.7;
  Box box0;
  box0.set_square(box_length_for(p0, jc.phi_init));
  place_random(p0, box0, 3, kPlacementGap);
  FireParams fp;
  fp.energy_floor = 1e-18;
  fp.progress_every = 64;
  QuasistaticState st0;
  st0.phi = jc.phi_init;
  st0.dphi = jc.dphi;

  Particles p = p0;
  Box box = box0;
  NeighborList nl(0.2);
  QuasistaticState st = st0;
  ASSERT_EQ(compress_quasistatic(p, box, nl, jc, fp, st, [](auto&&...) {}), JamOutcome::Jammed);
  ASSERT_GT(st.compressions, 5);

  Particles pc = p0;
  Box boxc = box0;
  NeighborList nlc(0.2);
  QuasistaticState stc = st0;
  volatile std::sig_atomic_t stop = 0;
  FireParams fps = fp;
  fps.stop = &stop;
  std::optional<QuasistaticState> s_saved;
  std::optional<FireProgress> m_saved;
  Particles p_saved;
  Box box_saved;
  MinimisationHooks hooks;
  hooks.on_progress = [&](const QuasistaticState& s, const Particles& pp, const Box& bb,
                          const FireProgress& m) {
    if (s.compressions == 5) stop = 1;
    if (stop) {
      s_saved = s;
      m_saved = m;
      p_saved = pp;
      box_saved = bb;
    }
  };
  ASSERT_EQ(compress_quasistatic(
                pc, boxc, nlc, jc, fps, stc, [](auto&&...) {}, hooks),
            JamOutcome::Stopped);
  ASSERT_TRUE(s_saved && m_saved);
  EXPECT_FALSE(s_saved->minimized);
  EXPECT_GE(s_saved->round, 1);

  QuasistaticState sr = *s_saved;
  NeighborList fresh(0.2);
  MinimisationHooks resume;
  resume.resume = &*m_saved;
  ASSERT_EQ(compress_quasistatic(
                p_saved, box_saved, fresh, jc, fp, sr, [](auto&&...) {}, resume),
            JamOutcome::Jammed);
  expect_same(p_saved, p);
  EXPECT_EQ(box_saved.Lx, box.Lx);
  EXPECT_EQ(sr.phi, st.phi);
  EXPECT_EQ(sr.compressions, st.compressions);
  EXPECT_EQ(sr.iterations, st.iterations);
  EXPECT_EQ(sr.energy, st.energy);
  EXPECT_EQ(sr.max_force, st.max_force);
  EXPECT_EQ(sr.round, 0);

  QuasistaticState done = st; // minimised: nothing in progress to resume
  EXPECT_THROW(compress_quasistatic(
                   p_saved, box_saved, fresh, jc, fp, done, [](auto&&...) {}, resume),
               std::invalid_argument);
}
