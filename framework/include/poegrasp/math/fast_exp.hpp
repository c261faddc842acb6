// exp(x) for x <= 0, for the sums of kernel terms in the hot loop of Eq. 23. glibc's exp is
// correctly rounded but costs a function call with range checks per term; this inline version
// (Cody-Waite reduction by ln 2, degree-13 Taylor polynomial on |r| <= ln 2 / 2, whose remainder
// is below 5e-18 relative, evaluated by Estrin's scheme) stays within a few ulp of std::exp and
// lets the compiler keep it in registers. Below -708 it returns 0 (no subnormals: such terms are
// far below any cut-off).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace poegrasp {

inline double expNonPositive(double x) {
  // Written without branches or integer conversions so that loops of it vectorise (the
  // instruction-set clones of core/simd.hpp); the values are those of the scalar form.
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // high bits of ln 2 (exact product with k)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const bool in_range = x > -708.0;  // false for NaN too
  const double xc = in_range ? x : 0.0;
  // k = the nearest integer to x log2 e, in [-1021, 0], rounded by adding and subtracting
  // 1.5 * 2^52 (round to nearest even, as std::nearbyint in the default rounding mode; only the
  // sign of a zero differs, which changes nothing below). std::nearbyint itself is inlined as a
  // vector instruction only for AVX-512 (vrndscale): GCC 12 leaves a call in the AVX2 and SSE2
  // clones, and the call kept every loop of exps there scalar.
  constexpr double kRound = 6755399441055744.0;
  const double kd = (xc * kLog2e + kRound) - kRound;
  const double r = (xc - kd * kLn2Hi) - kd * kLn2Lo;
  // The degree-13 Taylor polynomial (1/n! coefficients) by Estrin's scheme: pairs, then powers
  // r^2, r^4, r^8, so the longest chain of dependent operations is 8 instead of Horner's 26.
  // The loops of kernel terms were bound by that chain's latency, not by the arithmetic.
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double q0 = 1.0 + r, q1 = 0.5 + r * (1.0 / 6.0), q2 = 1.0 / 24.0 + r * (1.0 / 120.0),
               q3 = 1.0 / 720.0 + r * (1.0 / 5040.0), q4 = 1.0 / 40320.0 + r * (1.0 / 362880.0),
               q5 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0), q6 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const double s0 = q0 + r2 * q1, s1 = q2 + r2 * q3, s2 = q4 + r2 * q5;
  const double t0 = s0 + r4 * s1, t1 = s2 + r4 * q6;
  const double p = t0 + r8 * t1;
  // 2^k: adding 2^52 + 1023 puts the integer k + 1023 (in [2, 1023]) in the low mantissa bits,
  // exactly; shifting those bits into the exponent field (the high bits fall off) gives 2^k.
  const double biased = kd + (4503599627370496.0 + 1023.0);
  std::uint64_t bits;
  std::memcpy(&bits, &biased, sizeof bits);
  bits <<= 52;
  double two_k;
  std::memcpy(&two_k, &bits, sizeof two_k);
  return in_range ? p * two_k : 0.0;
}

}  // namespace poegrasp

namespace poegrasp {

/// exp(x) in single precision for x <= 0, where ~1e-7 relative is enough (Alg. 1's mixture
/// weights, ContactModel::sampleConditional's scratch pass): the same scheme as expNonPositive
/// (reduction by ln 2 in two parts, then a degree-6 Taylor polynomial on |r| <= ln 2 / 2, whose
/// remainder is below 1.3e-7 relative, about two single-precision ulps) in 16 lanes instead of 8.
/// Arguments below -80 (and NaN) are taken as -80: the result, e^-80 = 2e-35, is never subnormal
/// (subnormal arithmetic is slow on x86) and a clamp is one operation where a select of 0 is two.
inline float expNonPositiveF(float x) {
  constexpr float kLog2e = 1.44269504f;
  constexpr float kLn2Hi = 0.693145752f;  // 12 significant bits: k * kLn2Hi is exact for |k| < 2^11
  constexpr float kLn2Lo = 1.42860677e-6f;
  // (-80 < NaN) is false: NaN gives -80 too. A select of values: std::max's select of
  // references is left as a branch in the AVX2 and SSE2 clones, which kept the loop scalar.
  const float xc = -80.0f < x ? x : -80.0f;
  constexpr float kRound = 12582912.0f;                // 1.5 * 2^23: as in expNonPositive
  const float kf = (xc * kLog2e + kRound) - kRound;  // in [-115, 0]
  const float r = (xc - kf * kLn2Hi) - kf * kLn2Lo;
  const float r2 = r * r, r4 = r2 * r2;
  const float q0 = 1.0f + r, q1 = 0.5f + r * (1.0f / 6.0f), q2 = 1.0f / 24.0f + r * (1.0f / 120.0f);
  const float p = (q0 + r2 * q1) + r4 * (q2 + r2 * (1.0f / 720.0f));
  // 2^k as in expNonPositive: k + 127 in the low mantissa bits of 2^23 + 127 + k, shifted into
  // the exponent field.
  const float biased = kf + (8388608.0f + 127.0f);
  std::uint32_t bits;
  std::memcpy(&bits, &biased, sizeof bits);
  bits <<= 23;
  float two_k;
  std::memcpy(&two_k, &bits, sizeof two_k);
  return p * two_k;
}

}  // namespace poegrasp
