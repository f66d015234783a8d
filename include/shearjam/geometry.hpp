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
// distances is exact; intersection is detected separately with orientation tests.
// Ties are broken deterministically (first minimum found wins).
inline SpineGeometry spine_distance(Vec2 d, Vec2 ui, double ai, Vec2 uj, double aj) {
  SpineGeometry g;
  g.r2 = INFINITY;
  for (double sg : {-1.0, 1.0}) { // tips of i against spine j
    const double px = d.x + sg * ai * ui.x, py = d.y + sg * ai * ui.y;
    const double tt = clamp_abs(px * uj.x + py * uj.y, aj);
    const double ex = px - tt * uj.x, ey = py - tt * uj.y;
    const double r2 = ex * ex + ey * ey;
    if (r2 < g.r2) {
      g.r2 = r2;
      g.s = sg * ai;
      g.t = tt;
    }
  }
  for (double sg : {-1.0, 1.0}) { // tips of j against spine i
    const double qx = sg * aj * uj.x - d.x, qy = sg * aj * uj.y - d.y; // q - c_i
    const double ss = clamp_abs(qx * ui.x + qy * ui.y, ai);
    const double ex = ss * ui.x - qx, ey = ss * ui.y - qy;
    const double r2 = ex * ex + ey * ey;
    if (r2 < g.r2) {
      g.r2 = r2;
      g.s = ss;
      g.t = sg * aj;
    }
  }
  // Proper crossing: the tips of each spine lie strictly on opposite sides of the other's line.
  const double c1 = cross2(uj.x, uj.y, d.x + ai * ui.x, d.y + ai * ui.y);
  const double c2 = cross2(uj.x, uj.y, d.x - ai * ui.x, d.y - ai * ui.y);
  const double c3 = cross2(ui.x, ui.y, aj * uj.x - d.x, aj * uj.y - d.y);
  const double c4 = cross2(ui.x, ui.y, -aj * uj.x - d.x, -aj * uj.y - d.y);
  if ((c1 * c2 < 0.0 && c3 * c4 < 0.0) || g.r2 == 0.0) {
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
