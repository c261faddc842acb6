// exp(x) for x <= 0, for the sums of kernel terms in the hot loop of Eq. 23. glibc's exp is
// correctly rounded but costs a function call with range checks per term; this inline version
// (Cody-Waite reduction by ln 2, degree-13 Taylor polynomial on |r| <= ln 2 / 2, whose remainder
// is below 5e-18 relative) stays within a few ulp of std::exp and lets the compiler keep it in
// registers. Below -708 it returns 0 (no subnormals: such terms are far below any cut-off).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace poegrasp {

inline double expNonPositive(double x) {
  if (!(x > -708.0)) return 0.0;  // also NaN -> 0
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // high bits of ln 2 (exact product with k)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double kd = std::nearbyint(x * kLog2e);
  const double r = (x - kd * kLn2Hi) - kd * kLn2Lo;
  // Horner, 1/n! coefficients up to n = 13.
  double p = 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const std::int64_t k = static_cast<std::int64_t>(kd);  // in [-1022, 0]
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double two_k;
  std::memcpy(&two_k, &bits, sizeof two_k);
  return p * two_k;
}

}  // namespace poegrasp
