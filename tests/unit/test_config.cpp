// Strict input: a table of bad configs and --set values, each with the message it must give.
#include <gtest/gtest.h>

#include "shearjam/config.hpp"

using namespace shearjam;

namespace {

struct Bad {
  std::string toml;
  std::vector<std::string> sets;
  std::string message; // substring the error must contain
};

} // namespace

TEST(Config, DefaultsAndRoundTrip) {
  const Config c = parse_config("", "empty");
  EXPECT_EQ(c.system.N, 1024);
  EXPECT_EQ(c.system.alpha, 4.0);
  EXPECT_EQ(c.system.phi, 0.90);
  EXPECT_EQ(c.system.radius_ratio, 1.4);
  EXPECT_EQ(c.shear.rate, 1e-4);
  EXPECT_EQ(c.shear.strain, 10.0);
  EXPECT_EQ(c.shear.discard, 2.0);
  EXPECT_EQ(c.integrator.dt, 0.02);
  EXPECT_EQ(c.output.dir, "run");
  EXPECT_EQ(c.output.sample_every, 0.01);
  // The resolved TOML parses back to the same values, exactly.
  Config d;
  d.system.phi = 0.8765432109876543;
  d.shear.rate = 3.3e-7;
  d.output.dir = "a \"quoted\" dir";
  const Config e = parse_config(to_toml(d), "roundtrip");
  EXPECT_EQ(e.system.phi, d.system.phi);
  EXPECT_EQ(e.shear.rate, d.shear.rate);
  EXPECT_EQ(e.output.dir, d.output.dir);
  EXPECT_EQ(to_json(e), to_json(d));
}

TEST(Config, OverridesGoThroughTheSameChecks) {
  const Config c = parse_config("[system]\nphi = 0.8\n", "x",
                                {"system.phi=0.85", "shear.rate = 2e-5", "output.dir=out/a b",
                                 "system.N=64"});
  EXPECT_EQ(c.system.phi, 0.85);
  EXPECT_EQ(c.shear.rate, 2e-5);
  EXPECT_EQ(c.output.dir, "out/a b");
  EXPECT_EQ(c.system.N, 64);
}

TEST(Config, BadInputTable) {
  const std::vector<Bad> table = {
      {"[system]\nphi = 1.5\n", {}, "system.phi = 1.5 is out of range (allowed: 0 < phi < 1)"},
      {"[system]\nphi = 0.0\n", {}, "system.phi = 0.0 is out of range"},
      {"[system]\nphi = nan\n", {}, "system.phi = nan is not finite"},
      {"[system]\nalpha = inf\n", {}, "system.alpha = inf is not finite"},
      {"[system]\nalpha = -0.5\n", {}, "system.alpha = -0.5 is out of range (allowed: alpha >= 0)"},
      {"[system]\nN = 0\n", {}, "system.N = 0 is out of range (allowed: N >= 1)"},
      {"[system]\nN = 101\n", {}, "system.N = 101 must be even"},
      {"[system]\nN = 10.5\n", {}, "system.N = 10.5 has the wrong type (expected an integer)"},
      {"[system]\nN = \"many\"\n", {}, "system.N = \"many\" has the wrong type"},
      {"[system]\nradius_ratio = 0.9\n", {}, "system.radius_ratio = 0.9 is out of range"},
      {"[system]\nseed = -1\n", {}, "system.seed = -1 is out of range"},
      {"[system]\ncolor = 3\n", {}, "unknown key system.color"},
      {"[sytem]\nN = 3\n", {}, "unknown section [sytem]"},
      {"[shear]\nrate = 0\n", {}, "shear.rate = 0.0 is out of range (allowed: rate > 0)"},
      {"[shear]\nrate = -1e-4\n", {}, "shear.rate = -0.0001 is out of range"},
      {"[shear]\nstrain = 1.0\ndiscard = 1.0\n", {}, "shear.discard = 1.0 is out of range (allowed: 0 <= discard < strain = 1.0)"},
      {"[shear]\ndiscard = -1\n", {}, "shear.discard = -1.0 is out of range"},
      {"[integrator]\ndt = 0\n", {}, "integrator.dt = 0.0 is out of range (allowed: dt > 0)"},
      {"[output]\nsample_every = 0\n", {}, "output.sample_every = 0.0 is out of range"},
      {"[output]\nsample_every = 20.0\n", {}, "output.sample_every = 20.0 is out of range (allowed: 0 < sample_every <= strain = 10.0)"},
      {"[output]\ndir = 3\n", {}, "output.dir = 3 has the wrong type (expected a string)"},
      {"[system\nN=3", {}, "TOML syntax error at line 1"},
      {"system = 3\n", {}, "system must be a section [system]"},
      {"", {"system.phi=2"}, "system.phi = 2.0 is out of range"},
      {"", {"system.phi=abc"}, "system.phi = abc is not a valid value"},
      {"", {"system.phii=0.5"}, "unknown key system.phii"},
      {"", {"phi=0.5"}, "expected section.key=value"},
      {"", {"shear.rate=nan"}, "shear.rate = nan is not finite"},
  };
  for (const auto& b : table) {
    try {
      parse_config(b.toml, "test.toml", b.sets);
      ADD_FAILURE() << "accepted: " << b.toml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos)
          << "message: " << e.what() << "\nexpected to contain: " << b.message;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    }
  }
}
