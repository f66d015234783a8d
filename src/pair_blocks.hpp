#pragma once
// The pair law of the forces-only kernels, written once for a block of listed pairs and used by
// the fused loops (pair_scatter.hpp: the whole list in forces.cpp, the blocks in
// forces_blocks.cpp) and FIRE's endpoint kernel, so every pair has the same expressions. Private to src/.
// Everything is always_inline so that each multiversioned clone gets its own vector code.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "shearjam/box.hpp"
#include "shearjam/contact.hpp"
#include "shearjam/forces.hpp"

// V8 values pass between always_inline helpers only (never across a call), so the baseline
// clone's ABI note about 64-byte vectors does not apply (to the end of this header).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace shearjam::detail {

// Pairs per block: the block's scratch stays in L1 and the loop over it vectorises.
inline constexpr std::size_t kPairBlock = 64;

// Eight doubles as one value (GCC vector extension): eight pairs' inputs at a time, lowered to
// one AVX-512 register, two AVX2 or four SSE2 registers by each multiversioned clone.
typedef double V8 __attribute__((vector_size(64)));
typedef std::int64_t V8i __attribute__((vector_size(64)));
typedef double V4 __attribute__((vector_size(32)));

// out[k][q] = in[q][k] for the first `cols` columns k: an 8 x 8 transpose in registers (three
// rounds of two-source shuffles; the unused columns' shuffles are dead code).
template <int cols>
__attribute__((always_inline)) inline void transpose8(const V8 (&r)[8], V8 (&c)[cols]) {
  V8 t[8], u[8];
  for (int q = 0; q < 8; q += 2) { // t: (r_q[k], r_q+1[k]) pairs, even k then odd k
    t[q] = __builtin_shuffle(r[q], r[q + 1], V8i{0, 8, 2, 10, 4, 12, 6, 14});
    t[q + 1] = __builtin_shuffle(r[q], r[q + 1], V8i{1, 9, 3, 11, 5, 13, 7, 15});
  }
  for (int h = 0; h < 8; h += 4) // u[h + k']: rows h..h+3 of columns k', k' + 4 (k' = 0..3)
    for (int e = 0; e < 2; ++e) {
      u[h + e] = __builtin_shuffle(t[h + e], t[h + 2 + e], V8i{0, 1, 8, 9, 4, 5, 12, 13});
      u[h + 2 + e] = __builtin_shuffle(t[h + e], t[h + 2 + e], V8i{2, 3, 10, 11, 6, 7, 14, 15});
    }
  for (int k = 0; k < 4; ++k) { // u[k] holds column k (and k + 4) of rows 0..3, u[4 + k] of 4..7
    if (k < cols) c[k] = __builtin_shuffle(u[k], u[4 + k], V8i{0, 1, 2, 3, 8, 9, 10, 11});
    if (k + 4 < cols)
      c[k + 4] = __builtin_shuffle(u[k], u[4 + k], V8i{4, 5, 6, 7, 12, 13, 14, 15});
  }
}

__attribute__((always_inline)) inline V8 load8(const double* p) {
  V8 v;
  std::memcpy(&v, p, sizeof(V8));
  return v;
}
__attribute__((always_inline)) inline void store8(double* p, const V8& v) {
  std::memcpy(p, &v, sizeof(V8));
}
__attribute__((always_inline)) inline V4 load4(const void* p) {
  V4 v;
  std::memcpy(&v, p, sizeof(V4));
  return v;
}

// A per-particle constant for the packing: particle i's entry of `array`, or, with `type`
// set, table[type[i]] (Species: the same values, one byte read per particle instead of eight).
struct ConstantColumn {
  const double* array = nullptr;
  const std::uint8_t* type = nullptr;
  double table[2] = {0.0, 0.0};
  __attribute__((always_inline)) double at(std::size_t i) const {
    return type == nullptr ? array[i] : (type[i] != 0 ? table[1] : table[0]);
  }
};

__attribute__((always_inline)) inline std::int64_t bits(double x) {
  std::int64_t b;
  std::memcpy(&b, &x, sizeof(b));
  return b;
}

// Particles i .. i + 7 of column c, into out (an out-parameter: GCC warns of the baseline
// clone's ABI for this function's vector return even where it is inlined).
__attribute__((always_inline)) inline void load8(const ConstantColumn& c, std::size_t i, V8& out) {
  if (c.type == nullptr) {
    std::memcpy(&out, c.array + i, sizeof(V8));
    return;
  }
  V8i t;
  for (int q = 0; q < 8; ++q) t[q] = c.type[i + q];
  // a bitwise select (all-ones lanes where the type is 1): exactly the table's values
  const V8i big = t != 0, lo = V8i{} + bits(c.table[0]), hi = V8i{} + bits(c.table[1]);
  const V8i v = (big & hi) | (~big & lo);
  std::memcpy(&out, &v, sizeof(V8));
}

// The radii and spine half-lengths of p as the packing reads them: by type when the owner
// set the field's species tables, else the arrays.
inline ConstantColumn radius_column(const Particles& p, const Species& s) {
  return s.on ? ConstantColumn{nullptr, p.type.data(), {s.R[0], s.R[1]}}
              : ConstantColumn{p.R.data(), nullptr, {0.0, 0.0}};
}
inline ConstantColumn spine_column(const Particles& p, const Species& s) {
  return s.on ? ConstantColumn{nullptr, p.type.data(), {s.a[0], s.a[1]}}
              : ConstantColumn{p.a.data(), nullptr, {0.0, 0.0}};
}

// The packed inputs of disks [i0, i1) (see PackedDisk) into pk[0 .. i1 - i0): eight disks'
// columns transposed into their rows at a time, the rest one by one.
__attribute__((always_inline)) inline void
pack_disks(std::size_t i0, std::size_t i1, const double* __restrict x, const double* __restrict y,
           const ConstantColumn& R, PackedDisk* __restrict pk) {
  std::size_t i = i0;
  for (; i + 8 <= i1; i += 8) {
    const V8 zero{};
    V8 cols[8] = {load8(x + i), load8(y + i), zero, zero, zero, zero, zero, zero};
    load8(R, i, cols[2]);
    V8 rows[8];
    transpose8<8>(cols, rows);
    for (int q = 0; q < 8; ++q) std::memcpy(&pk[i - i0 + q], &rows[q], sizeof(PackedDisk));
  }
  for (; i < i1; ++i) pk[i - i0] = {x[i], y[i], R.at(i), 0.0};
}

// Columns x, y, R of the packed disks pk[idx[0..7]]: two 32-byte rows per register, then two
// rounds of shuffles.
__attribute__((always_inline)) inline void disk_columns(const PackedDisk* __restrict pk,
                                                        const std::int32_t* __restrict idx,
                                                        V8 (&c)[3]) {
  V8 r[4]; // r[k] = rows 2k, 2k + 1
  for (int k = 0; k < 4; ++k) // concatenated in registers (not through memory: no forwarding)
    r[k] = __builtin_shufflevector(load4(&pk[idx[2 * k]]), load4(&pk[idx[2 * k + 1]]), 0, 1, 2, 3,
                                   4, 5, 6, 7);
  // (x, y) of rows 0..3 and 4..7, and R of them
  const V8 a = __builtin_shuffle(r[0], r[1], V8i{0, 4, 8, 12, 1, 5, 9, 13});
  const V8 e = __builtin_shuffle(r[2], r[3], V8i{0, 4, 8, 12, 1, 5, 9, 13});
  const V8 ra = __builtin_shuffle(r[0], r[1], V8i{2, 6, 10, 14, 3, 7, 11, 15});
  const V8 re = __builtin_shuffle(r[2], r[3], V8i{2, 6, 10, 14, 3, 7, 11, 15});
  c[0] = __builtin_shuffle(a, e, V8i{0, 1, 2, 3, 8, 9, 10, 11});
  c[1] = __builtin_shuffle(a, e, V8i{4, 5, 6, 7, 12, 13, 14, 15});
  c[2] = __builtin_shuffle(ra, re, V8i{0, 1, 2, 3, 8, 9, 10, 11});
}

// Disks: force on i of each pair q < m of the block (I[q], J[q]) into gx, gy (k_e / 2R_s);
// returns how many pairs have coincident centres (a blow-up, located by the caller). The
// separations and contact distances are loaded eight pairs at a time (disk_columns), then one
// dependency-free loop: minimum image, overlap 1 - r/d_ij and |F|/r = overlap / (d_ij r) with
// one division; branch-free since about half the listed pairs touch.
__attribute__((always_inline)) inline std::int64_t
disk_block(std::size_t m, const std::int32_t* __restrict I, const std::int32_t* __restrict J,
           const PackedDisk* __restrict pk, ImageBox b, double* __restrict gx,
           double* __restrict gy) {
  alignas(64) double sdx[kPairBlock], sdy[kPairBlock], sd[kPairBlock];
  std::size_t q = 0;
  for (; q + 8 <= m; q += 8) {
    V8 ci[3], cj[3];
    disk_columns(pk, I + q, ci);
    disk_columns(pk, J + q, cj);
    store8(sdx + q, ci[0] - cj[0]);
    store8(sdy + q, ci[1] - cj[1]);
    store8(sd + q, ci[2] + cj[2]);
  }
  for (; q < m; ++q) {
    const PackedDisk &pi = pk[I[q]], &pj = pk[J[q]];
    sdx[q] = pi.x - pj.x, sdy[q] = pi.y - pj.y, sd[q] = pi.R + pj.R;
  }
  std::int64_t coincident = 0;
  for (q = 0; q < m; ++q) {
    double dx = sdx[q], dy = sdy[q];
    Box::minimum_image(dx, dy, b);
    const double r2 = dx * dx + dy * dy;
    const double c = harmonic_contact(r2, std::max(std::sqrt(r2), 1e-300), sd[q]).c;
    gx[q] = c * dx;
    gy[q] = c * dy;
    coincident += r2 == 0.0;
  }
  return coincident;
}

// The first coincident pair of a block in pair order, counted into tot (a blow-up: no normal);
// its indices are the block's (I, J), which the caller maps to particles if they differ.
inline void locate_coincident(std::size_t m, const std::int32_t* I, const std::int32_t* J,
                              const PackedDisk* pk, ImageBox b, ForceTotals& tot) {
  for (std::size_t q = 0; q < m; ++q) {
    double dx = pk[I[q]].x - pk[J[q]].x, dy = pk[I[q]].y - pk[J[q]].y;
    Box::minimum_image(dx, dy, b);
    if (dx * dx + dy * dy == 0.0 && tot.crossed++ == 0) {
      tot.crossed_i = I[q];
      tot.crossed_j = J[q];
    }
  }
}

// Rods: the per-pair inputs of a block, gathered into contiguous scratch.
struct RodScratch {
  alignas(64) double dx[kPairBlock], dy[kPairBlock], uxi[kPairBlock], uyi[kPairBlock],
      uxj[kPairBlock], uyj[kPairBlock], ai[kPairBlock], aj[kPairBlock], d[kPairBlock];
  alignas(64) double flag[kPairBlock]; // 0: no contact, 1: contact, 2: redo with pair_force
};

// The packed inputs of particles [i0, i1) (see PackedParticle) into pk[0 .. i1 - i0): eight
// particles' columns transposed into their eight rows at a time, the rest one by one. x, y, a
// and R are indexed by particle, the spine directions from i0 (ux[0] is particle i0's).
__attribute__((always_inline)) inline void
pack_rods(std::size_t i0, std::size_t i1, const double* __restrict x, const double* __restrict y,
          const double* __restrict ux, const double* __restrict uy, const ConstantColumn& a,
          const ConstantColumn& R, PackedParticle* __restrict pk) {
  std::size_t i = i0;
  for (; i + 8 <= i1; i += 8) {
    const V8 zero{};
    V8 cols[8] = {load8(x + i), load8(y + i), load8(ux + (i - i0)), load8(uy + (i - i0)),
                  zero, zero, zero, zero};
    load8(a, i, cols[4]);
    load8(R, i, cols[5]);
    V8 rows[8];
    transpose8<8>(cols, rows);
    for (int q = 0; q < 8; ++q) std::memcpy(&pk[i - i0 + q], &rows[q], sizeof(V8));
  }
  for (; i < i1; ++i)
    pk[i - i0] = {x[i], y[i], ux[i - i0], uy[i - i0], a.at(i), R.at(i), 0.0, 0.0};
}

// Columns x, y, ux, uy, a, R of the packed rows pk[idx[0..7]], instead of 48 lane-by-lane loads.
__attribute__((always_inline)) inline void packed_columns(const PackedParticle* __restrict pk,
                                                          const std::int32_t* __restrict idx,
                                                          V8 (&c)[6]) {
  V8 r[8];
  for (int q = 0; q < 8; ++q) std::memcpy(&r[q], &pk[idx[q]], sizeof(V8));
  transpose8<6>(r, c);
}

// Rods: the per-pair inputs of a block, from the packed particles into contiguous scratch.
// Eight pairs at a time through packed_columns, the rest one by one; the same subtractions and
// sums as reading the particle arrays, so the same bits.
__attribute__((always_inline)) inline void rod_load(std::size_t m, const std::int32_t* __restrict I,
                                                    const std::int32_t* __restrict J,
                                                    const PackedParticle* __restrict pk,
                                                    RodScratch& s) {
  std::size_t q = 0;
  for (; q + 8 <= m; q += 8) {
    V8 ci[6], cj[6];
    packed_columns(pk, I + q, ci);
    packed_columns(pk, J + q, cj);
    const V8 dx = ci[0] - cj[0], dy = ci[1] - cj[1], d = ci[5] + cj[5];
    store8(s.dx + q, dx);
    store8(s.dy + q, dy);
    store8(s.uxi + q, ci[2]);
    store8(s.uyi + q, ci[3]);
    store8(s.uxj + q, cj[2]);
    store8(s.uyj + q, cj[3]);
    store8(s.ai + q, ci[4]);
    store8(s.aj + q, cj[4]);
    store8(s.d + q, d);
  }
  for (; q < m; ++q) {
    const PackedParticle &pi = pk[I[q]], &pj = pk[J[q]];
    s.dx[q] = pi.x - pj.x;
    s.dy[q] = pi.y - pj.y;
    s.uxi[q] = pi.ux;
    s.uyi[q] = pi.uy;
    s.uxj[q] = pj.ux;
    s.uyj[q] = pj.uy;
    s.ai[q] = pi.a;
    s.aj[q] = pj.a;
    s.d[q] = pi.R + pj.R;
  }
}

// The vectorisable part of a rod block: spine distance and force of each loaded pair.
__attribute__((always_inline)) inline void
rod_block(int m, ImageBox im, double* __restrict bdx, double* __restrict bdy,
          const double* __restrict buxi, const double* __restrict buyi,
          const double* __restrict buxj, const double* __restrict buyj,
          const double* __restrict bai, const double* __restrict baj, const double* __restrict bd,
          double* __restrict bfx, double* __restrict bfy, double* __restrict bti,
          double* __restrict btj, double* __restrict bflag) {
  for (int q = 0; q < m; ++q) {
    double dx = bdx[q], dy = bdy[q];
    Box::minimum_image(dx, dy, im);
    bdx[q] = dx;
    bdy[q] = dy;
    // spine_distance() written out with selects only (no branch, so the loop vectorises);
    // the expressions are the same, so are the results.
    const double uix = buxi[q], uiy = buyi[q], ujx = buxj[q], ujy = buyj[q];
    const double ai = bai[q], aj = baj[q];
    const double di = dx * uix + dy * uiy, dj = dx * ujx + dy * ujy, cc = uix * ujx + uiy * ujy;
    const double xj = ujx * dy - ujy * dx, xi = uix * dy - uiy * dx, sn = ujx * uiy - ujy * uix;
    const double tp = dj + ai * cc, tm = dj - ai * cc, pp = xj + ai * sn, pm = xj - ai * sn;
    const double tpc = std::min(std::max(tp, -aj), aj), tmc = std::min(std::max(tm, -aj), aj);
    const double rp = pp * pp + (tp - tpc) * (tp - tpc), rm = pm * pm + (tm - tmc) * (tm - tmc);
    const double sp = aj * cc - di, sm = -aj * cc - di, qp = -aj * sn - xi, qm = aj * sn - xi;
    const double spc = std::min(std::max(sp, -ai), ai), smc = std::min(std::max(sm, -ai), ai);
    const double rq = qp * qp + (sp - spc) * (sp - spc), rn = qm * qm + (sm - smc) * (sm - smc);
    double r2 = rm, gs = -ai, gt = tmc;
    bool b = rp < r2;
    r2 = b ? rp : r2, gs = b ? ai : gs, gt = b ? tpc : gt;
    b = rn < r2;
    r2 = b ? rn : r2, gs = b ? smc : gs, gt = b ? -aj : gt;
    b = rq < r2;
    r2 = b ? rq : r2, gs = b ? spc : gs, gt = b ? aj : gt;
    const double dij = bd[q];
    // 0/1 masks as doubles (comparisons feeding selects), so the whole body vectorises
    const double crossed =
        ((pp * pm < 0.0 ? 1.0 : 0.0) * (qp * qm < 0.0 ? 1.0 : 0.0)) + (r2 == 0.0 ? 1.0 : 0.0);
    const double touch = r2 < dij * dij ? 1.0 : 0.0;
    const double special = crossed + (std::abs(sn) <= kParallelTolerance ? 1.0 : 0.0);
    const double c = touch * harmonic_contact(r2, std::sqrt(std::max(r2, 1e-300)), dij).c;
    const double gx = c * (dx + gs * uix - gt * ujx);
    const double gy = c * (dy + gs * uiy - gt * ujy);
    bfx[q] = gx;
    bfy[q] = gy;
    bti[q] = gs * (uix * gy - uiy * gx);
    btj[q] = -gt * (ujx * gy - ujy * gx);
    bflag[q] = (touch + crossed > 0.0) ? (special > 0.0 ? 2.0 : 1.0) : 0.0;
  }
}

// A pair flagged 2 by rod_block (nearly parallel or crossed spines) redone by the scalar
// pair_force. Returns false when the pair adds nothing (no contact, or crossed: *crossed set).
__attribute__((always_inline)) inline bool rod_redo(const RodScratch& s, std::size_t q, double Ri,
                                                    double Rj, double& gx, double& gy, double& ti,
                                                    double& tj, bool& crossed) {
  const PairForce pf = pair_force({s.dx[q], s.dy[q]}, {s.uxi[q], s.uyi[q]}, s.ai[q], Ri,
                                  {s.uxj[q], s.uyj[q]}, s.aj[q], Rj, false);
  crossed = pf.contact && pf.crossed;
  if (!pf.contact || pf.crossed) return false;
  gx = pf.fx, gy = pf.fy, ti = pf.tau_i, tj = pf.tau_j;
  return true;
}

} // namespace shearjam::detail

#pragma GCC diagnostic pop
