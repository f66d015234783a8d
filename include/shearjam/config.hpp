#pragma once
// Run configuration: read once from TOML (plus --set overrides) into plain validated structs.
// Every key is optional and has the default shown; unknown sections or keys, wrong types,
// NaN/inf and out-of-range values are rejected with a ConfigError naming key, value and range.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shearjam {

class ConfigError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SystemConfig {
  std::int64_t N = 1024;     // particles, >= 1; even unless radius_ratio == 1
  double alpha = 4.0;        // asphericity A/R, >= 0
  double phi = 0.90;         // packing fraction, (0, 1)
  double radius_ratio = 1.4; // R_big / R_small, >= 1
  std::int64_t seed = 1;     // RNG seed for the initial placement, >= 0
};

struct ShearConfig {
  double rate = 1e-4;   // strain rate (1/t0), > 0
  double strain = 10.0; // total strain, > 0
  double discard = 2.0; // transient strain excluded from averages, [0, strain)
};

struct IntegratorConfig {
  double dt = 0.02; // Heun step (t0), > 0
};

struct OutputConfig {
  std::string dir = "run";    // output directory (--out overrides)
  double sample_every = 0.01; // strain between samples, (0, strain]
};

struct Config {
  SystemConfig system;
  ShearConfig shear;
  IntegratorConfig integrator;
  OutputConfig output;
};

// Parses TOML text (source names the file in messages), applies "section.key=value"
// overrides, validates. Throws ConfigError.
Config parse_config(const std::string& toml_text, const std::string& source,
                    const std::vector<std::string>& overrides = {});
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// Range and consistency checks (also run by parse_config). Throws ConfigError.
void validate(const Config& c);

// The fully resolved configuration as TOML text and as JSON (same sections and keys).
std::string to_toml(const Config& c);
nlohmann::json to_json(const Config& c);

} // namespace shearjam
