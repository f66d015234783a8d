#pragma once
// The forces a Heun step uses (Heun::forces() right after begin()) against the O(N^2)
// all-images reference (reference.hpp): the same contacts, and forces and torques to 1e-10 of
// the largest entry. For the tests of flows that deform the box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference.hpp"
#include "shearjam/integrator.hpp"

namespace testing_support {

inline void expect_step_matches_reference(const shearjam::Particles& p, const shearjam::Box& box,
                                          const shearjam::NeighborList& nl,
                                          const shearjam::Heun& heun, long step) {
  using namespace shearjam;
  ForceField f;
  f.resize(p.size());
  ForceTotals tot;
  std::vector<ContactRecord> rec;
  compute_forces(p, box, nl, f, tot, true, &rec);
  const ref::AllPairs r = ref::all_pairs(p, box);
  ASSERT_EQ(rec.size(), r.contacts.size()) << "step " << step;
  for (const auto& c : rec) ASSERT_NE(r.contacts.find({c.i, c.j}), r.contacts.end());
  double scale = 0.0;
  for (std::size_t i = 0; i < f.fx.size(); ++i)
    scale = std::max({scale, std::abs(r.fx[i]), std::abs(r.fy[i]), std::abs(r.tau[i])});
  ASSERT_GT(scale, 0.0);
  const ForceField& hf = heun.forces(); // the forces the step itself uses
  for (std::size_t i = 0; i < f.fx.size(); ++i) {
    EXPECT_NEAR(hf.fx[i], r.fx[i], 1e-10 * scale) << "step " << step;
    EXPECT_NEAR(hf.fy[i], r.fy[i], 1e-10 * scale) << "step " << step;
    EXPECT_NEAR(hf.tau[i], r.tau[i], 1e-10 * scale) << "step " << step;
  }
}

} // namespace testing_support
