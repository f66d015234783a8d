#pragma once
// Shortest distance between two spherocylinder spines in 2D and the contact classification of
// the paper (Sec. II A, Fig. 3). Pure value kernels, no state: inlined into the pair loop.
//
// A spine i is the segment c_i + s u_i, |s| <= a_i (a_i = alpha R_i the half-length, u_i the
// unit vector along the spine). All functions take the separation d = c_i - c_j (already
// minimum-imaged) and work in coordinates centred on c_j.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "shearjam/box.hpp"

namespace shearjam {

enum class ContactType : std::uint8_t { TipTip = 0, TipSide = 1, SideSide = 2 };

inline const char* contact_type_name(ContactType t) {
  switch (t) {
  case ContactType::TipTip: return "tip-tip";
  case ContactType::TipSide: return "tip-side";
  case ContactType::SideSide: return "side-side";
  }
  return "?";
}

// Two spines are "parallel" for the side-side midpoint rule when |sin(theta_i - theta_j)| is at
// most this (the paper's |theta_i - theta_j| <= 1e-8).
inline constexpr double kParallelTolerance = 1e-8;

struct SpineGeometry {
  double r2 = 0.0;      // squared shortest spine-spine distance
  double s = 0.0;       // closest point on spine i: c_i + s u_i, s in [-a_i, a_i]
  double t = 0.0;       // closest point on spine j: c_j + t u_j, t in [-a_j, a_j]
  bool crossed = false; // the spines intersect (r = 0): an unphysical, unrecoverable overlap
};

inline double clamp_abs(double v, double a) { return std::clamp(v, -a, a); }
inline double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Shortest distance between spine i (centre d, direction ui, half-length ai >= 0) and spine j
// (centre 0, direction uj, half-length aj >= 0). In 2D two non-intersecting segments are
// closest at an end point of one of them, so the minimum over the four tip-to-segment
// distances is exact. Everything is expressed through six scalars of the pair: for a tip at
// signed offset, its distance to the other spine is perp^2 + (along - clamp(along))^2, and the
// spines cross exactly when the tips of each lie strictly on opposite sides of the other's
// line (perpendicular offsets of opposite sign). Ties go to the first minimum found.
inline SpineGeometry spine_distance(Vec2 d, Vec2 ui, double ai, Vec2 uj, double aj) {
  const double di = d.x * ui.x + d.y * ui.y;       // d . u_i
  const double dj = d.x * uj.x + d.y * uj.y;       // d . u_j
  const double c = ui.x * uj.x + ui.y * uj.y;      // u_i . u_j
  const double xj = cross2(uj.x, uj.y, d.x, d.y);  // u_j x d: offset of c_i from line j
  const double xi = cross2(ui.x, ui.y, d.x, d.y);  // u_i x d
  const double sn = cross2(uj.x, uj.y, ui.x, ui.y); // u_j x u_i
  // tips of i (c_i +- ai u_i) against spine j
  const double tp = dj + ai * c, tm = dj - ai * c;       // along j
  const double pp = xj + ai * sn, pm = xj - ai * sn;     // perpendicular to j
  const double tpc = clamp_abs(tp, aj), tmc = clamp_abs(tm, aj);
  const double rp = pp * pp + (tp - tpc) * (tp - tpc);
  const double rm = pm * pm + (tm - tmc) * (tm - tmc);
  // tips of j (+- aj u_j) against spine i, relative to c_i
  const double sp = aj * c - di, sm = -aj * c - di;      // along i
  const double qp = -aj * sn - xi, qm = aj * sn - xi;    // perpendicular to i (u_i x (q - c_i))
  const double spc = clamp_abs(sp, ai), smc = clamp_abs(sm, ai);
  const double rq = qp * qp + (sp - spc) * (sp - spc);
  const double rn = qm * qm + (sm - smc) * (sm - smc);
  // Branch-free selection: which tip wins is data dependent and would mispredict often.
  SpineGeometry g;
  g.r2 = rm;
  g.s = -ai;
  g.t = tmc;
  bool b = rp < g.r2;
  g.r2 = b ? rp : g.r2, g.s = b ? ai : g.s, g.t = b ? tpc : g.t;
  b = rn < g.r2;
  g.r2 = b ? rn : g.r2, g.s = b ? smc : g.s, g.t = b ? -aj : g.t;
  b = rq < g.r2;
  g.r2 = b ? rq : g.r2, g.s = b ? spc : g.s, g.t = b ? aj : g.t;
  if ((pp * pm < 0.0 && qp * qm < 0.0) || g.r2 == 0.0) {
    g.crossed = true;
    g.r2 = 0.0;
  }
  return g;
}

// Contact type of an overlapping pair (r < dij), by the paper's rule: side-to-side when two tips
// lie alongside the other spine (their perpendicular foot falls on it) within dij; otherwise
// tip-to-side when the closest point on one spine is interior, else tip-to-tip. Disks
// (ai = aj = 0) have only tip-tip contacts. For side-side contacts between spines parallel to
// within kParallelTolerance, g.s and g.t are moved to the midpoint of the overlapping stretch
// and g.r2 recomputed (paper Fig. 3c).
inline ContactType classify_contact(Vec2 d, Vec2 ui, double ai, Vec2 uj, double aj, double dij,
                                    SpineGeometry& g) {
  if (ai == 0.0 && aj == 0.0) return ContactType::TipTip;
  int alongside = 0;
  for (double sg : {-1.0, 1.0}) {
    const double px = d.x + sg * ai * ui.x, py = d.y + sg * ai * ui.y;
    const double tu = px * uj.x + py * uj.y;
    if (std::abs(tu) <= aj && std::abs(cross2(uj.x, uj.y, px, py)) < dij) ++alongside;
    const double qx = sg * aj * uj.x - d.x, qy = sg * aj * uj.y - d.y;
    const double su = qx * ui.x + qy * ui.y;
    if (std::abs(su) <= ai && std::abs(cross2(ui.x, ui.y, qx, qy)) < dij) ++alongside;
  }
  if (alongside >= 2) {
    const double sn = cross2(ui.x, ui.y, uj.x, uj.y);
    if (std::abs(sn) <= kParallelTolerance) {
      // Overlap of the two spines projected on the axis of j, then its midpoint.
      const double cd = d.x * uj.x + d.y * uj.y, cu = ai * (ui.x * uj.x + ui.y * uj.y);
      const double lo = std::max(std::min(cd - cu, cd + cu), -aj);
      const double hi = std::min(std::max(cd - cu, cd + cu), aj);
      g.t = clamp_abs(0.5 * (lo + hi), aj);
      const double qx = g.t * uj.x - d.x, qy = g.t * uj.y - d.y;
      g.s = clamp_abs(qx * ui.x + qy * ui.y, ai);
      const double ex = d.x + g.s * ui.x - g.t * uj.x, ey = d.y + g.s * ui.y - g.t * uj.y;
      g.r2 = ex * ex + ey * ey;
    }
    return ContactType::SideSide;
  }
  const bool s_interior = std::abs(g.s) < ai;
  const bool t_interior = std::abs(g.t) < aj;
  return (s_interior || t_interior) ? ContactType::TipSide : ContactType::TipTip;
}

} // namespace shearjam
