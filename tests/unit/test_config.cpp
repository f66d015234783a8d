// Strict input: a table of bad configs and --set values, each with the message it must give.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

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

// The table lives in tests/bad_inputs.tsv; the CLI test runs the same rows through
// `shearjam run` and checks exit status 2 and that nothing was written.
TEST(Config, BadInputTable) {
  std::ifstream in(SHEARJAM_BAD_INPUTS);
  ASSERT_TRUE(in) << SHEARJAM_BAD_INPUTS;
  auto unescape = [](const std::string& t) {
    std::string out;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] == '\\' && i + 1 < t.size() && t[i + 1] == 'n') {
        out += '\n';
        ++i;
      } else {
        out += t[i];
      }
    }
    return out;
  };
  std::vector<Bad> table;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    ASSERT_NE(t2, std::string::npos) << line;
    Bad b{unescape(line.substr(0, t1)), {}, line.substr(t2 + 1)};
    std::stringstream sets(line.substr(t1 + 1, t2 - t1 - 1));
    for (std::string v; std::getline(sets, v, ';');) b.sets.push_back(v);
    table.push_back(b);
  }
  ASSERT_GE(table.size(), 30u);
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

TEST(Config, ResumeComparesEverythingButStrainAndWhere) {
  Config a;
  Config b = a;
  b.shear.strain = 50.0;
  b.output.dir = "elsewhere";
  b.output.checkpoint_every = 60.0;
  EXPECT_EQ(first_difference(a, b), "");
  b.shear.rate = 2e-5;
  EXPECT_EQ(first_difference(a, b), "shear.rate");
  b = a;
  b.output.trajectory_every = 0.5;
  EXPECT_EQ(first_difference(a, b), "output.trajectory_every");
  b = a;
  b.init.from = "x.gsd";
  EXPECT_EQ(first_difference(a, b), "init.from");
}
