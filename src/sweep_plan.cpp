#include "shearjam/sweep_plan.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "shearjam/simulation.hpp"

namespace shearjam {
namespace {

struct AxisValue {
  std::string literal; // TOML literal for --set
  std::string label;   // for the directory name
};

std::string label_of(const std::string& name, const toml::node& v) {
  if (auto i = v.as_integer()) return std::to_string(i->get());
  if (auto f = v.as_floating_point()) {
    const double d = f->get();
    if (name == "phi") return fmt::format("{:.4f}", d);
    return fmt::format("{:g}", d);
  }
  if (auto s = v.as_string()) {
    std::string out;
    for (char ch : s->get()) out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-') ? ch : '_';
    return out;
  }
  return "value";
}

std::string literal_of(const toml::node& v) {
  if (auto i = v.as_integer()) return std::to_string(i->get());
  if (auto f = v.as_floating_point()) {
    std::string s = fmt::format("{}", f->get());
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  }
  if (auto s = v.as_string()) return "\"" + s->get() + "\"";
  if (auto b = v.as_boolean()) return b->get() ? "true" : "false";
  return "";
}

std::vector<AxisValue> axis_values(const std::string& key, const toml::node& n) {
  const std::string name = key.substr(key.find('.') + 1);
  std::vector<AxisValue> out;
  if (const auto* a = n.as_array()) {
    for (const auto& v : *a) {
      if (!(v.is_number() || v.is_string()))
        throw ConfigError(fmt::format("sweep: \"{}\" holds a value that is neither a number nor a string", key));
      out.push_back({literal_of(v), label_of(name, v)});
    }
  } else if (const auto* t = n.as_table()) {
    auto get = [&](const char* k) {
      const auto* v = t->get(k);
      if (!v || !v->is_number())
        throw ConfigError(fmt::format("sweep: \"{}\" range needs numbers start, stop, step (missing or not a "
                                      "number: {})", key, k));
      return v->is_integer() ? static_cast<double>(v->as_integer()->get()) : v->as_floating_point()->get();
    };
    for (auto&& [k, v] : *t)
      if (k.str() != "start" && k.str() != "stop" && k.str() != "step")
        throw ConfigError(fmt::format("sweep: \"{}\" range has unknown key {} (allowed: start, stop, step)", key, k.str()));
    const double start = get("start"), stop = get("stop"), step = get("step");
    // all three integers (a range of seeds): integer values
    const bool integers = t->get("start")->is_integer() && t->get("stop")->is_integer() && t->get("step")->is_integer();
    if (!(step > 0) || !std::isfinite(start) || !std::isfinite(stop))
      throw ConfigError(fmt::format("sweep: \"{}\" range step = {} (allowed: step > 0, finite start and stop)", key, step));
    const double n_values = std::floor((stop - start) / step + 1e-9) + 1;
    if (n_values > static_cast<double>(kMaxSweepPoints))
      throw ConfigError(fmt::format("sweep: \"{}\" range has {:.3g} values (allowed: at most {})", key, n_values,
                                    kMaxSweepPoints));
    const long n_steps = std::lround(n_values) - 1;
    for (long k = 0; k <= n_steps; ++k) {
      if (integers) {
        const toml::value<std::int64_t> node(std::llround(start) + k * std::llround(step));
        out.push_back({literal_of(node), label_of(name, node)});
        continue;
      }
      // 12 significant digits: 0.80 + 3 * 0.01 is 0.83, not 0.8300000000000001
      const double v = std::stod(fmt::format("{:.12g}", start + static_cast<double>(k) * step));
      toml::value<double> node(v);
      out.push_back({literal_of(node), label_of(name, node)});
    }
  } else {
    throw ConfigError(fmt::format("sweep: \"{}\" must be a list or a range {{start, stop, step}}", key));
  }
  if (out.empty()) throw ConfigError(fmt::format("sweep: axis \"{}\" is empty", key));
  return out;
}

// [sweep.follow."leader"]: keys whose values change together with an axis (one value per
// value of the leader, in order), e.g. a strain and discard for each rate. They do not enter
// the directory names. Returned per axis: (key, values).
using Followers = std::vector<std::pair<std::string, std::vector<AxisValue>>>;
std::vector<Followers> followers_of(const toml::table* follow, const std::vector<std::string>& axes,
                                    const std::vector<std::vector<AxisValue>>& values) {
  std::vector<Followers> out(axes.size());
  if (!follow) return out;
  for (auto&& [lk, lv] : *follow) {
    const std::string leader(lk.str());
    const auto it = std::find(axes.begin(), axes.end(), leader);
    if (it == axes.end())
      throw ConfigError(fmt::format("sweep: sweep.follow.\"{}\" follows a key that is not an axis of [sweep]", leader));
    const auto* keys = lv.as_table();
    if (!keys)
      throw ConfigError(fmt::format("sweep: sweep.follow.\"{}\" must be a section of \"section.key\" = [values]", leader));
    const auto a = static_cast<std::size_t>(it - axes.begin());
    for (auto&& [fk, fv] : *keys) {
      const std::string key(fk.str());
      if (key.find('.') == std::string::npos || std::find(axes.begin(), axes.end(), key) != axes.end())
        throw ConfigError(fmt::format("sweep: sweep.follow.\"{}\": \"{}\" must name section.key and not be an "
                                      "axis itself", leader, key));
      if (!fv.as_array())
        throw ConfigError(fmt::format("sweep: sweep.follow.\"{}\": \"{}\" must be a list", leader, key));
      auto vals = axis_values(key, fv);
      if (vals.size() != values[a].size())
        throw ConfigError(fmt::format("sweep: sweep.follow.\"{}\": \"{}\" has {} values (allowed: exactly "
                                      "{}, one per value of {})", leader, key, vals.size(), values[a].size(), leader));
      out[a].emplace_back(key, std::move(vals));
    }
  }
  return out;
}

} // namespace

double estimated_cost_seconds(const Config& c) {
  const double steps = static_cast<double>(steps_for(c.shear.strain, c.shear.rate, c.integrator.dt));
  return steps * static_cast<double>(c.system.N) * (c.system.alpha > 0 ? 170e-9 : 65e-9);
}

double estimated_jam_cost_seconds(const Config& c) {
  const double n = static_cast<double>(c.system.N);
  return c.system.alpha > 0 ? 1.0 * n * n : 0.004 * n;
}

SweepPlan parse_sweep_plan(const std::string& text, const std::string& source) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("sweep: {}: TOML syntax error at line {}: {}", source, e.source().begin.line,
                                  e.description()));
  }
  SweepPlan plan;
  std::vector<std::vector<AxisValue>> values;
  const toml::table* follow = nullptr;
  if (const auto* sw = tbl["sweep"].as_table()) {
    for (auto&& [k, v] : *sw) {
      const std::string key(k.str());
      if (key == "command") {
        const auto* c = v.as_string();
        if (!c || (c->get() != "run" && c->get() != "jam"))
          throw ConfigError("sweep: sweep.command must be \"run\" (shear runs, the default) or "
                            "\"jam\" (compressions)");
        plan.command = c->get();
        continue;
      }
      if (key == "follow") {
        if (!(follow = v.as_table()))
          throw ConfigError("sweep: sweep.follow must be a section ([sweep.follow.\"section.key\"])");
        continue;
      }
      if (key.find('.') == std::string::npos)
        throw ConfigError(fmt::format("sweep: key \"{}\" must name section.key (e.g. \"system.phi\")", key));
      plan.axes.push_back(key);
      values.push_back(axis_values(key, v));
    }
  } else if (tbl.contains("sweep")) {
    throw ConfigError("sweep: [sweep] must be a section");
  }
  // Axes in a fixed, readable order (TOML tables do not keep the file's order): the state
  // variables first, the seed last, anything else alphabetically in between.
  {
    static const std::vector<std::string> first = {"system.alpha", "system.phi", "shear.rate"};
    auto rank = [&](const std::string& k) {
      const auto it = std::find(first.begin(), first.end(), k);
      if (it != first.end()) return static_cast<int>(it - first.begin());
      return k == "system.seed" ? 1000 : 100;
    };
    std::vector<std::size_t> perm(plan.axes.size());
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::stable_sort(perm.begin(), perm.end(), [&](auto a, auto b) { return rank(plan.axes[a]) < rank(plan.axes[b]); });
    std::vector<std::string> axes;
    std::vector<std::vector<AxisValue>> vals;
    for (auto i : perm) axes.push_back(plan.axes[i]), vals.push_back(values[i]);
    plan.axes = axes;
    values = vals;
  }
  const auto followers = followers_of(follow, plan.axes, values);
  // The number of points before any is built: a plan of 10^9 points is refused at once.
  double count = 1;
  for (const auto& v : values) count *= static_cast<double>(v.size());
  if (count > static_cast<double>(kMaxSweepPoints))
    throw ConfigError(fmt::format("sweep: the axes give {:.3g} points (allowed: at most {}; split the plan)", count,
                                  kMaxSweepPoints));
  tbl.erase("sweep");
  if (const auto* init = tbl["init"].as_table())
    if (const auto* from = init->get("from"); from && from->is_string() && from->as_string()->get() == "previous") {
      plan.init_previous = true;
      tbl["init"].as_table()->erase("from");
      if (plan.command == "jam")
        throw ConfigError("sweep: [init] from = \"previous\" chains shear rates; a jam sweep "
                          "starts every point from a random placement (allowed: no init.from)");
    }
  std::stringstream base;
  base << tbl;
  // The product of the axes, the last axis fastest.
  std::vector<std::size_t> idx(values.size(), 0);
  for (bool more = true; more;) {
    SweepPoint p;
    for (std::size_t a = 0; a < values.size(); ++a) {
      const std::string& key = plan.axes[a];
      const std::string name = key.substr(key.find('.') + 1);
      p.overrides.push_back(key + "=" + values[a][idx[a]].literal);
      p.name += (p.name.empty() ? "" : "/") + name + "=" + values[a][idx[a]].label;
      for (const auto& [fkey, fvalues] : followers[a]) p.overrides.push_back(fkey + "=" + fvalues[idx[a]].literal);
    }
    p.index = idx;
    if (p.name.empty()) p.name = "point";
    try {
      p.config = parse_config(base.str(), source, p.overrides);
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("sweep point {}: {}", p.name, e.what()));
    }
    p.cost_seconds = plan.command == "jam" ? estimated_jam_cost_seconds(p.config)
                                           : estimated_cost_seconds(p.config);
    plan.points.push_back(std::move(p));
    more = false;
    for (std::size_t a = values.size(); a-- > 0;) {
      if (++idx[a] < values[a].size()) {
        more = true;
        break;
      }
      idx[a] = 0;
    }
  }
  std::set<std::string> names;
  for (const auto& pt : plan.points)
    if (!names.insert(pt.name).second)
      throw ConfigError(fmt::format("sweep: two points share the directory {} (values that differ only "
                                    "beyond the name's precision)", pt.name));
  if (plan.init_previous)
    for (const auto& pt : plan.points)
      if (pt.config.shear.pure())
        throw ConfigError(fmt::format(
            "sweep point {}: [init] from = \"previous\" with shear.protocol = \"pure\": a "
            "pure-shear run ends in a rectangular box, which cannot start another (allowed: no "
            "init.from, or a square configuration)",
            pt.name));
  if (plan.init_previous) {
    // Within each group equal in every axis but the rate (and the keys that follow the rate),
    // each point starts from the final configuration of the next higher rate.
    const auto rate_axis = std::find(plan.axes.begin(), plan.axes.end(), "shear.rate") - plan.axes.begin();
    std::map<std::vector<std::size_t>, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
      std::vector<std::size_t> key = plan.points[i].index;
      if (rate_axis < static_cast<long>(key.size())) key[rate_axis] = 0;
      groups[key].push_back(i);
    }
    for (auto& [k, g] : groups) {
      std::sort(g.begin(), g.end(), [&](auto a, auto b) { return plan.points[a].config.shear.rate > plan.points[b].config.shear.rate; });
      for (std::size_t q = 1; q < g.size(); ++q) plan.points[g[q]].depends_on = static_cast<int>(g[q - 1]);
    }
  }
  return plan;
}

} // namespace shearjam
