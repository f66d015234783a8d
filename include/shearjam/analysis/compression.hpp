#pragma once
// Compression runs (`shearjam jam`) in the analysis: one record per summary.json with a
// "jamming" block, the table jamming.csv, and per (alpha, N, protocol) the means over seeds
// that Figs. 9, 17 and 18 set beside the shear-driven phi_J and Z_J.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shearjam {

struct JamRecord {
  std::string path;
  double alpha = 0;
  long long N = 0, seed = 0;
  std::string protocol;
  bool converged = false;
  std::map<std::string, double> values; // the numeric entries of the jamming block
};

// The quantities averaged over seeds (names of the summary's jamming block).
inline const char* const kJamQuantities[] = {"phi_J",         "Z_J",          "Z_J_side_once",
                                             "rattler_fraction", "frac_tip_tip", "frac_tip_side",
                                             "frac_side_side", "S2"};

// Reads a jam summary; returns an error message, empty on success.
std::string read_jam_summary(const nlohmann::json& j, const std::string& path, JamRecord& r);

// jamming.csv: a row per compression (alpha, N, seed, protocol, converged, every quantity).
std::string jamming_csv(const std::vector<JamRecord>& runs);

// fits.json "compression": per (alpha, N, protocol) over the converged runs, each quantity as
// {mean, err, sd} with err = sd / sqrt(n) (null for a single run), plus runs and not_converged.
nlohmann::json compression_summary(const std::vector<JamRecord>& runs);

} // namespace shearjam
