#pragma once
// sin and cos of an angle in plain IEEE double arithmetic: the same bits on every x86-64, in
// every vector lane and in both clones of a multiversioned loop. (glibc's sincos does not
// promise that: its FMA and SSE2 variants differ in the last bit for ~0.07% of arguments, which
// a chaotic sheared packing amplifies into a different run.) Used for every spine direction.
#include <cstddef>

namespace shearjam {

// |x| up to this (radians) is reduced in double-double by a three-part pi/2; beyond it
// sin_cos_array falls back to libm (a spine angle never gets near it: 10^6 rad is a strain of
// millions at the rotation rates of sheared rods).
inline constexpr double kTrigReductionLimit = 1.0e6;

// s = sin x, c = cos x for |x| <= kTrigReductionLimit, within 1.2 ulp of the exact values
// (tests/unit/test_trig.cpp against long double). Branch-free, so loops over it vectorise.
inline void sin_cos(double x, double& s, double& c) {
  // x = k pi/2 + r, |r| <= pi/4: k rounded to nearest with the 1.5 2^52 trick (baseline x86-64
  // has no rounding instruction); pi/2 = P1 + P2 + P3, P1 and P2 of 33 bits so k P1, k P2 are
  // exact for |k| < 2^20, and r carried as r + dr.
  constexpr double kMagic = 0x1.8p52;
  constexpr double P1 = 0x1.921fb544p+0, P2 = 0x1.0b4611a6p-34, P3 = 0x1.3198a2e037073p-69;
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  const double k = (x * kTwoOverPi + kMagic) - kMagic;
  const double t = x - k * P1;
  const double y1 = t - k * P2;
  const double lo = ((t - y1) - k * P2) - k * P3;
  const double r = y1 + lo, dr = lo - (r - y1);
  const double q = k - 4.0 * ((0.25 * k - 0.375 + kMagic) - kMagic); // k mod 4, in {0,1,2,3}
  // Taylor series to r^17 and r^16: truncation below 1e-19 for |r| <= pi/4.
  constexpr double S3 = -1.0 / 6.0, S5 = 1.0 / 120.0, S7 = -1.0 / 5040.0, S9 = 1.0 / 362880.0,
                   S11 = -1.0 / 39916800.0, S13 = 1.0 / 6227020800.0, S15 = -1.0 / 1307674368000.0,
                   S17 = 1.0 / 355687428096000.0;
  constexpr double C4 = 1.0 / 24.0, C6 = -1.0 / 720.0, C8 = 1.0 / 40320.0, C10 = -1.0 / 3628800.0,
                   C12 = 1.0 / 479001600.0, C14 = -1.0 / 87178291200.0,
                   C16 = 1.0 / 20922789888000.0;
  const double z = r * r;
  const double ps =
      S3 + z * (S5 + z * (S7 + z * (S9 + z * (S11 + z * (S13 + z * (S15 + z * S17))))));
  const double pc = C4 + z * (C6 + z * (C8 + z * (C10 + z * (C12 + z * (C14 + z * C16)))));
  const double hz = 0.5 * z, w = 1.0 - hz;
  // sin(r + dr) = sin r + dr cos r; cos(r + dr) = cos r - dr sin r; 1 - z/2 rounded to w with
  // its rounding error ((1 - w) - hz) added back.
  const double sr = (r + r * z * ps) + dr * w;
  const double cr = w + ((((1.0 - w) - hz) - r * dr) + z * z * pc);
  const bool odd = q == 1.0 || q == 3.0;
  const double a = odd ? cr : sr, b = odd ? sr : cr;
  s = q >= 2.0 ? -a : a;
  c = (q == 1.0 || q == 2.0) ? -b : b;
}

// s[i] = sin th[i], c[i] = cos th[i] for n angles (vectorised; libm beyond the reduction
// limit and for non-finite angles).
void sin_cos_array(const double* th, double* s, double* c, std::size_t n);

} // namespace shearjam
