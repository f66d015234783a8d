// Rheology fits on synthetic data with known answers: the critical-scaling fit recovers
// phi_J, beta, y within two errors and its errors are honest (coverage over noise draws);
// Herschel-Bulkley fits recover p0 and n, and the power-law fit phi_J; damaged summaries are
// reported by path and skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "shearjam/analysis/rheology.hpp"
#include "shearjam/analysis/runs.hpp"
#include "tmp_dir.hpp"

using namespace shearjam;

namespace {

// The paper's alpha = 4 values (Sec. III A 2) and a smooth scaling function.
constexpr double kPhiJ = 0.9058, kBeta = 2.98, kY = 0.85;
const std::vector<double> kC = {-4.3, 4.0, 1.0};

double scaling_p(double phi, double rate) {
  const double znu = kBeta + kY, q = kY / znu;
  const double x = (phi - kPhiJ) / std::pow(rate, 1.0 / znu);
  return std::pow(rate, q) * std::exp(kC[0] + kC[1] * x + kC[2] * x * x);
}

struct Data {
  std::vector<double> phi, rate, p, err;
};

// The paper's window 0.88 <= phi <= 0.911 at 1e-5 <= rate <= 1e-4, 1% relative noise.
Data scaling_data(std::mt19937_64& rng, double rel = 0.01) {
  std::normal_distribution<double> g(0.0, 1.0);
  Data d;
  for (double phi : {0.880, 0.885, 0.890, 0.895, 0.900, 0.903, 0.906, 0.908, 0.911})
    for (double rate : {1e-4, 6e-5, 4e-5, 2e-5, 1e-5}) {
      const double p = scaling_p(phi, rate);
      d.phi.push_back(phi);
      d.rate.push_back(rate);
      d.err.push_back(rel * p);
      d.p.push_back(p * (1.0 + rel * g(rng)));
    }
  return d;
}

} // namespace

TEST(ScalingFit, RecoversParametersWithinTwoErrors) {
  std::mt19937_64 rng(11);
  const Data d = scaling_data(rng);
  for (int order : {2, 4}) {
    const FitResult f = fit_scaling(d.phi, d.rate, d.p, d.err, order);
    ASSERT_TRUE(f.ok) << f.reason;
    EXPECT_NEAR(f.p[0], kPhiJ, 2 * f.err[0]) << "order " << order;
    EXPECT_NEAR(f.p[1], kBeta, 2 * f.err[1]) << "order " << order;
    EXPECT_NEAR(f.p[2], kY, 2 * f.err[2]) << "order " << order;
    EXPECT_LT(f.chi2_dof(), 1.6);
    EXPECT_LT(f.err[0], 0.002); // the data determine phi_J to better than 0.2%
  }
}

// Over 60 noise draws the true value lies within one reported error about 68% of the time
// (binomial 1-sigma spread at n = 60 is 6%; accepted 50-85%).
TEST(ScalingFit, ErrorsAreHonest) {
  std::mt19937_64 rng(2024);
  int inside[3] = {0, 0, 0}, n = 0;
  const double truth[3] = {kPhiJ, kBeta, kY};
  for (int draw = 0; draw < 60; ++draw) {
    const Data d = scaling_data(rng);
    const FitResult f = fit_scaling(d.phi, d.rate, d.p, d.err, 2);
    if (!f.ok) continue;
    ++n;
    for (int k = 0; k < 3; ++k) inside[k] += std::abs(f.p[k] - truth[k]) < f.err[k];
  }
  ASSERT_GE(n, 57);
  for (int k = 0; k < 3; ++k) {
    const double frac = static_cast<double>(inside[k]) / n;
    EXPECT_GT(frac, 0.50) << "parameter " << k;
    EXPECT_LT(frac, 0.85) << "parameter " << k;
  }
}

TEST(ScalingFit, ReportsFailureRatherThanANumber) {
  std::mt19937_64 rng(5);
  Data d = scaling_data(rng);
  Data two;
  for (std::size_t i = 0; i < d.phi.size(); ++i)
    if (d.rate[i] == 1e-4 || d.rate[i] == 2e-5)
      two.phi.push_back(d.phi[i]), two.rate.push_back(d.rate[i]), two.p.push_back(d.p[i]), two.err.push_back(d.err[i]);
  const FitResult f2 = fit_scaling(two.phi, two.rate, two.p, two.err, 2); // 18 points, 2 rates
  EXPECT_FALSE(f2.ok);
  EXPECT_NE(f2.reason.find("at least 3"), std::string::npos) << f2.reason;
  d.phi.resize(6), d.rate.resize(6), d.p.resize(6), d.err.resize(6); // too few points
  EXPECT_FALSE(fit_scaling(d.phi, d.rate, d.p, d.err, 4).ok);
}

// p = p0 + c rate^n with p0 = 0.5 (phi - 0.90)^1.1, c = 2, n = 0.4; 1% noise.
TEST(HerschelBulkley, RecoversYieldStressExponentAndPhiJ) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const double phij = 0.90, ybar = 1.1, c = 2.0, nexp = 0.4;
  std::vector<double> phis, p0, p0e;
  for (double phi : {0.91, 0.92, 0.93, 0.94, 0.95, 0.96}) {
    const double y0 = 0.5 * std::pow(phi - phij, ybar);
    std::vector<double> r, y, e;
    for (double rate : {1e-6, 3e-6, 1e-5, 3e-5, 1e-4}) {
      const double v = y0 + c * std::pow(rate, nexp);
      r.push_back(rate);
      e.push_back(0.01 * v);
      y.push_back(v * (1 + 0.01 * g(rng)));
    }
    const FitResult f = fit_herschel_bulkley(r, y, e);
    ASSERT_TRUE(f.ok) << f.reason;
    EXPECT_NEAR(f.p[0], y0, 2 * f.err[0]) << phi;
    EXPECT_NEAR(f.p[2], nexp, 2 * f.err[2]) << phi;
    phis.push_back(phi);
    p0.push_back(f.p[0]);
    p0e.push_back(f.err[0]);
  }
  const FitResult pw = fit_phi_j_power(phis, p0, p0e);
  ASSERT_TRUE(pw.ok) << pw.reason;
  EXPECT_NEAR(pw.p[0], phij, 2 * pw.err[0]);
  EXPECT_NEAR(pw.p[2], ybar, 2 * pw.err[2]);
  const FitResult qd = fit_phi_j_quadratic(phis, p0, p0e);
  ASSERT_TRUE(qd.ok) << qd.reason;
  EXPECT_NEAR(qd.p[0], phij, 0.005); // a quadratic only approximates exponent 1.1
  const FitResult ln = fit_phi_j_linear(phis, p0, p0e);
  ASSERT_TRUE(ln.ok) << ln.reason;
  EXPECT_NEAR(ln.p[0], phij, 0.005); // nor does a line
}

// The linear phi_J fit (ybar = 1) from three packings, the fewest it takes: exact data give
// phi_J and c back, and its error scales with the yield stresses' errors.
TEST(PhiJ, LinearFromThreePackings) {
  const std::vector<double> phi = {0.905, 0.91, 0.92}, y0 = {0.1e-3, 0.2e-3, 0.4e-3};
  std::vector<double> e = {0.02e-3, 0.02e-3, 0.02e-3};
  const FitResult f = fit_phi_j_linear(phi, y0, e);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.p[0], 0.9, 1e-9);
  EXPECT_NEAR(f.p[1], 0.02, 1e-9);
  EXPECT_LT(f.chi2_dof(), 1e-12);
  for (double& v : e) v *= 2.0;
  const FitResult g = fit_phi_j_linear(phi, y0, e);
  EXPECT_NEAR(g.err[0], 2.0 * f.err[0], 1e-6 * f.err[0]);
  EXPECT_FALSE(fit_phi_j_linear({0.905, 0.91}, {0.1e-3, 0.2e-3}, {1e-5, 1e-5}).ok); // no dof
}

TEST(Collect, DamagedSummariesAreReportedAndSkipped) {
  testing_support::TmpDir d;
  namespace fs = std::filesystem;
  auto make = [&](const std::string& name, const std::string& summary) {
    fs::create_directories(d.path / name);
    std::ofstream(d.path / name / "config.toml") << "[system]\n";
    if (!summary.empty()) std::ofstream(d.path / name / "summary.json") << summary;
  };
  const std::string good = R"({"config": {"system": {"alpha": 4.0, "phi": 0.9, "N": 64, "seed": 1},
    "shear": {"rate": 1e-4}}, "strain": {"samples": 100, "sample_every": 0.01},
    "observables": {"p": {"mean": 0.01, "err": 0.001}}})";
  make("good", good);
  make("running", "");                       // in progress: no summary yet
  make("truncated", good.substr(0, 40));     // cut by a crash
  make("nokeys", R"({"config": {"system": {"alpha": 1}}})");
  const Collection c = collect_runs({d.path.string()});
  ASSERT_EQ(c.runs.size(), 1u);
  EXPECT_EQ(c.runs[0].obs.at("p").mean, 0.01);
  ASSERT_EQ(c.warnings.size(), 3u);
  for (const char* name : {"running", "truncated", "nokeys"}) {
    bool found = false;
    for (const auto& w : c.warnings) found = found || w.find((d.path / name).string()) != std::string::npos;
    EXPECT_TRUE(found) << name;
  }
}

TEST(Collect, DuplicatesCombineWithInverseVarianceWeights) {
  RunRecord a, b;
  a.alpha = b.alpha = 1.0;
  a.phi = b.phi = 0.85;
  a.rate = b.rate = 1e-4;
  a.N = b.N = 1024;
  a.obs["p"] = {1.0, 0.1};
  b.obs["p"] = {2.0, 0.2};
  const auto pts = combine_runs({a, b});
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].runs, 2);
  // weights 100 and 25: (100 * 1 + 25 * 2) / 125 = 1.2, error 1/sqrt(125)
  EXPECT_NEAR(pts[0].obs.at("p").mean, 1.2, 1e-12);
  EXPECT_NEAR(pts[0].obs.at("p").err, 1.0 / std::sqrt(125.0), 1e-12);
}

// The case of issue 11: alpha = 1, phi_J = 0.88, p0 = 0.02 (phi - phi_J)^1.1 and n = 0.4 above
// phi_J, Newtonian p = eta_p rate below it, rates 1e-4 ... 1e-7, 0.5% noise. Herschel-Bulkley
// fits below phi_J return yield stresses consistent with zero (some tiny and positive); when
// they enter the phi_J extrapolation (min_significance = 0: every p0 >= 0, the earlier rule)
// the fits are pulled far below phi_J. With the default rule they stay out, are listed with a
// reason, and phi_J comes out right.
namespace {
std::vector<StatePoint> newtonian_below_jamming() {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double phij = 0.88;
  std::vector<StatePoint> pts;
  for (double phi : {0.84, 0.85, 0.86, 0.87, 0.875, 0.885, 0.89, 0.90, 0.91, 0.92, 0.93})
    for (double rate : {1e-4, 4e-5, 1e-5, 4e-6, 1e-6, 4e-7, 1e-7}) {
      const double v = phi > phij ? 0.02 * std::pow(phi - phij, 1.1) + 0.05 * std::pow(rate, 0.4)
                                  : 0.01 * rate / ((phij - phi) * (phij - phi));
      StatePoint s;
      s.alpha = 1.0, s.phi = phi, s.rate = rate, s.N = 1024, s.runs = 1;
      for (const char* k : {"p", "sigma"}) s.obs[k] = {v * (1 + 0.005 * gauss(rng)), 0.005 * v};
      pts.push_back(s);
    }
  return pts;
}

const nlohmann::json* phi_j_entry(const nlohmann::json& fits, const char* method) {
  for (const auto& e : fits["phi_J"])
    if (e["quantity"] == "p" && e["method"] == method) return &e;
  return nullptr;
}
} // namespace

TEST(PhiJ, YieldStressesConsistentWithZeroStayOut) {
  const auto pts = newtonian_below_jamming();
  AnalysisConfig cfg;
  cfg.scaling_alpha = {};
  cfg.min_significance = 0.0; // the earlier rule: every p0 >= 0 enters
  const auto bad = analyze_points(pts, cfg);
  const auto* bp = phi_j_entry(bad, "power");
  const auto* bq = phi_j_entry(bad, "quadratic");
  ASSERT_TRUE(bp && bq);
  // Failure or a phi_J many errors from the truth: the problem exists.
  auto wrong = [](const nlohmann::json& e) {
    return e["status"] != "ok" || std::abs(e["phi_J"].get<double>() - 0.88) > 5 * e["phi_J_err"].get<double>() ||
           e["chi2_dof"].get<double>() > 5;
  };
  EXPECT_TRUE(wrong(*bp) || wrong(*bq)) << bp->dump() << "\n" << bq->dump();

  cfg.min_significance = 2.0;
  const auto fits = analyze_points(pts, cfg);
  const auto* pw = phi_j_entry(fits, "power");
  ASSERT_TRUE(pw);
  ASSERT_EQ((*pw)["status"], "ok") << pw->dump();
  EXPECT_NEAR((*pw)["phi_J"].get<double>(), 0.88, 2 * (*pw)["phi_J_err"].get<double>());
  EXPECT_NEAR((*pw)["exponent"].get<double>(), 1.1, 2 * (*pw)["exponent_err"].get<double>());
  EXPECT_LT((*pw)["chi2_dof"].get<double>(), 3.0);
  EXPECT_EQ((*pw)["N"], 1024);
  // every phi below phi_J is listed as left out, with a reason; none above
  std::vector<double> out;
  for (const auto& x : (*pw)["excluded"]) {
    out.push_back(x["phi"]);
    EXPECT_FALSE(x["reason"].get<std::string>().empty());
  }
  for (double phi : {0.84, 0.85, 0.86, 0.87, 0.875})
    EXPECT_NE(std::find(out.begin(), out.end(), phi), out.end()) << phi;
  for (double phi : out) EXPECT_LT(phi, 0.88);
  EXPECT_EQ((*pw)["used"].size(), 6u);
}

// Runs of different N never enter one fit: two sizes give two sets of entries.
TEST(PhiJ, SystemSizesAreFittedSeparately) {
  auto pts = newtonian_below_jamming();
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    StatePoint s = pts[i];
    s.N = 256;
    s.obs["p"].mean *= 1.5; // a "finite-size" shift that would spoil a mixed fit
    pts.push_back(s);
  }
  AnalysisConfig cfg;
  cfg.scaling_alpha = {};
  const auto fits = analyze_points(pts, cfg);
  int power = 0;
  for (const auto& e : fits["phi_J"])
    if (e["quantity"] == "p" && e["method"] == "power") {
      ++power;
      EXPECT_EQ(e["status"], "ok") << e.dump();
      EXPECT_EQ(e["used"].size(), 6u) << e.dump();
    }
  EXPECT_EQ(power, 2);
  for (const auto& e : fits["herschel_bulkley"]) EXPECT_EQ(e["points"], 7) << e.dump(); // 7 rates, not 14
}

// A phi_J given in the analysis config ([Z_J] alpha, phi_J) is used for Z_J, named as its source,
// and its error enters Z_J's error.
TEST(ZJ, KnownPhiJFromTheConfig) {
  std::vector<StatePoint> pts;
  for (double phi : {0.83, 0.84, 0.85})
    for (double rate : {1e-4, 1e-5}) {
      StatePoint s;
      s.alpha = 0.01, s.phi = phi, s.rate = rate, s.N = 256, s.runs = 1;
      s.obs["p"] = {rate, 0.01 * rate};
      s.obs["Z_no_rattlers"] = {4.0 + 10 * (phi - 0.84), 0.01};
      pts.push_back(s);
    }
  AnalysisConfig cfg;
  cfg.scaling_alpha = {};
  cfg.zj_alpha = {0.01};
  cfg.zj_phi = {0.8454};
  cfg.zj_phi_err = {0.0005};
  const auto fits = analyze_points(pts, cfg);
  ASSERT_EQ(fits["Z_J"].size(), 2u); // the smallest and the next-smallest rate
  const auto& z = fits["Z_J"][0];
  EXPECT_EQ(z["phi_J_source"], "config");
  EXPECT_EQ(z["rate"], 1e-5);
  EXPECT_EQ(z["rate_rank"], 0);
  EXPECT_NEAR(z["Z_J"].get<double>(), 4.0 + 10 * 0.0054, 1e-12);
  // interpolation error (0.6 and 0.4 of 0.01) and slope 10 times 0.0005, in quadrature
  EXPECT_NEAR(z["Z_J_err"].get<double>(), std::sqrt(0.46 * 0.46 * 1e-4 + 0.54 * 0.54 * 1e-4 + 25e-6), 1e-9);
  EXPECT_EQ(fits["Z_J"][1]["rate_rank"], 1);
}

// A rate-independent p over one decade leaves c and n of p = p0 + c rate^n undetermined (any
// n fits with c ~ 0): the fit is rejected with that reason and stays out of phi_J.
TEST(HerschelBulkley, UndeterminedFitsAreRejected) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<StatePoint> pts;
  for (double rate : {1e-3, 4e-4, 2e-4, 1e-4}) {
    StatePoint s;
    s.alpha = 4.0, s.phi = 0.93, s.rate = rate, s.N = 256, s.runs = 1;
    s.obs["p"] = {0.009 * (1 + 0.01 * gauss(rng)), 0.009 * 0.01};
    pts.push_back(s);
  }
  AnalysisConfig cfg;
  cfg.hb_rate_max = 1e-3;
  cfg.scaling_alpha = {};
  const auto fits = analyze_points(pts, cfg);
  bool rejected = false;
  for (const auto& e : fits["herschel_bulkley_rejected"])
    if (e["quantity"] == "p") rejected = e["reason"].get<std::string>().find("not determined") != std::string::npos;
  EXPECT_TRUE(rejected) << fits.dump();
  EXPECT_TRUE(fits["herschel_bulkley"].empty() || fits["herschel_bulkley"][0]["quantity"] != "p") << fits.dump();
}

// Three seeds whose means scatter more than their errors say: the combined error is the
// scatter's sd / sqrt(3), not the (too small) inverse-variance error.
TEST(Collect, SeedScatterBoundsTheCombinedError) {
  std::vector<RunRecord> rs(3);
  const double means[3] = {1.0, 1.3, 0.7};
  for (int k = 0; k < 3; ++k) {
    rs[k].alpha = 4.0, rs[k].phi = 0.9, rs[k].rate = 1e-4, rs[k].N = 256, rs[k].seed = k + 1;
    rs[k].obs["p"] = {means[k], 0.01};
  }
  const auto pts = combine_runs(rs);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_NEAR(pts[0].obs.at("p").mean, 1.0, 1e-12);
  EXPECT_NEAR(pts[0].obs.at("p").err, 0.3 / std::sqrt(3.0), 1e-12); // sd 0.3, n = 3
  rs[1].obs["p"].mean = 1.0 + 1e-4, rs[2].obs["p"].mean = 1.0 - 1e-4; // consistent seeds
  EXPECT_NEAR(combine_runs(rs)[0].obs.at("p").err, 0.01 / std::sqrt(3.0), 1e-12);
}
