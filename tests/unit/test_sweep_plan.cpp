// Sweep plans: the product of the axes, readable names, exact range values, the dependency
// chain of [init] from = "previous", and rejection of bad plans naming key and point.
#include <gtest/gtest.h>

#include "shearjam/sweep_plan.hpp"

using namespace shearjam;

TEST(SweepPlan, ProductNamesAndRanges) {
  const SweepPlan p = parse_sweep_plan(R"([system]
N = 64
[shear]
strain = 1.0
discard = 0.1
[sweep]
"system.seed" = [1, 2]
"shear.rate" = [1e-4, 1e-5]
"system.phi" = { start = 0.80, stop = 0.83, step = 0.01 }
"system.alpha" = [4.0]
)", "plan");
  ASSERT_EQ(p.points.size(), 16u);
  const std::vector<std::string> axes = {"system.alpha", "system.phi", "shear.rate", "system.seed"};
  EXPECT_EQ(p.axes, axes);
  EXPECT_EQ(p.points[0].name, "alpha=4/phi=0.8000/rate=0.0001/seed=1");
  EXPECT_EQ(p.points[15].name, "alpha=4/phi=0.8300/rate=1e-05/seed=2");
  EXPECT_EQ(p.points[12].config.system.phi, 0.83); // exactly 0.83, not 0.8300000000000001
  EXPECT_EQ(p.points[15].config.system.seed, 2);
  EXPECT_EQ(p.points[15].config.system.N, 64);
  EXPECT_GT(p.points[3].cost_seconds, p.points[0].cost_seconds); // slower rate, more steps
}

TEST(SweepPlan, InitPreviousChainsRatesDownwards) {
  const SweepPlan p = parse_sweep_plan(R"([shear]
strain = 1.0
discard = 0.1
[init]
from = "previous"
[sweep]
"system.phi" = [0.8, 0.9]
"shear.rate" = [1e-5, 1e-3, 1e-4]
)", "plan");
  ASSERT_TRUE(p.init_previous);
  for (const auto& pt : p.points) {
    if (pt.config.shear.rate == 1e-3) {
      EXPECT_EQ(pt.depends_on, -1);
    } else {
      ASSERT_GE(pt.depends_on, 0);
      const auto& dep = p.points[pt.depends_on];
      EXPECT_EQ(dep.config.system.phi, pt.config.system.phi);
      EXPECT_EQ(dep.config.shear.rate, pt.config.shear.rate == 1e-4 ? 1e-3 : 1e-4);
    }
    EXPECT_EQ(pt.config.init.from, "");
  }
}

namespace {
// The message a plan is refused with, or "accepted".
std::string message(const std::string& plan) {
  try {
    parse_sweep_plan(plan, "plan");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}
} // namespace

TEST(SweepPlan, BadPlansNameKeyAndPoint) {
  EXPECT_NE(message("[sweep]\n\"system.phi\" = [0.8, 1.5]\n").find("sweep point phi=1.5000: config: system.phi = 1.5 is out of range"), std::string::npos);
  EXPECT_NE(message("[sweep]\n\"system.phii\" = [0.8]\n").find("unknown key system.phii"), std::string::npos);
  EXPECT_NE(message("[sweep]\n\"system.phi\" = []\n").find("is empty"), std::string::npos);
  EXPECT_NE(message("[sweep]\n\"system.phi\" = { start = 0.8, stop = 0.7, step = 0.01 }\n").find("is empty"), std::string::npos);
  EXPECT_NE(message("[sweep]\n\"system.phi\" = { start = 0.8, stop = 0.9, step = 0 }\n").find("step"), std::string::npos);
  EXPECT_NE(message("[sweep]\n\"system.phi\" = [0.80001, 0.80002]\n").find("share the directory"), std::string::npos);
}

TEST(SweepPlan, FollowersChangeWithTheirAxisAndStayOutOfNames) {
  const SweepPlan p = parse_sweep_plan(R"([shear]
strain = 1.0
discard = 0.1
[init]
from = "previous"
[sweep]
"system.phi" = [0.8, 0.9]
"shear.rate" = [1e-3, 1e-4]
"system.seed" = [1, 2]
[sweep.follow."shear.rate"]
"shear.strain" = [4.0, 2.0]
"shear.discard" = [1.5, 0.5]
)", "plan");
  ASSERT_EQ(p.points.size(), 8u);
  EXPECT_EQ(p.points[0].name, "phi=0.8000/rate=0.001/seed=1");
  for (const auto& pt : p.points) {
    const bool fast = pt.config.shear.rate == 1e-3;
    EXPECT_EQ(pt.config.shear.strain, fast ? 4.0 : 2.0) << pt.name;
    EXPECT_EQ(pt.config.shear.discard, fast ? 1.5 : 0.5) << pt.name;
    if (fast) {
      EXPECT_EQ(pt.depends_on, -1) << pt.name;
    } else {
      // the chain links the same packing and seed, although strain and discard differ
      ASSERT_GE(pt.depends_on, 0) << pt.name;
      const auto& dep = p.points[pt.depends_on];
      EXPECT_EQ(dep.config.shear.rate, 1e-3);
      EXPECT_EQ(dep.config.system.phi, pt.config.system.phi);
      EXPECT_EQ(dep.config.system.seed, pt.config.system.seed);
    }
  }
}

TEST(SweepPlan, BadFollowersAreRefusedNamingTheKey) {
  auto refused = [](const std::string& extra) { return message("[sweep]\n\"shear.rate\" = [1e-3, 1e-4]\n" + extra); };
  EXPECT_NE(refused("[sweep.follow.\"shear.rate\"]\n\"shear.strain\" = [4.0]\n").find("has 1 values (allowed: exactly 2"), std::string::npos);
  EXPECT_NE(refused("[sweep.follow.\"system.phi\"]\n\"shear.strain\" = [4.0]\n").find("not an axis"), std::string::npos);
  EXPECT_NE(refused("[sweep.follow.\"shear.rate\"]\n\"shear.rate\" = [4.0, 2.0]\n").find("not be an axis"), std::string::npos);
  EXPECT_NE(refused("[sweep.follow.\"shear.rate\"]\n\"shear.strainn\" = [4.0, 2.0]\n").find("unknown key shear.strainn"), std::string::npos);
  EXPECT_NE(refused("[sweep.follow.\"shear.rate\"]\n\"shear.discard\" = [4.0, 20.0]\n").find("shear.discard"), std::string::npos);
}

// A pure-shear run ends in a rectangular box, so it cannot start the next rate of a chain.
TEST(SweepPlan, PureShearChainsAreRefused) {
  try {
    parse_sweep_plan(R"([shear]
protocol = "pure"
strain = 0.5
discard = 0.1
[init]
from = "previous"
[sweep]
"shear.rate" = [1e-3, 1e-4]
)", "plan");
    FAIL() << "accepted a pure-shear chain";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("shear.protocol = \"pure\""), std::string::npos) << e.what();
  }
}
