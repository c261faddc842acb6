#include <gtest/gtest.h>

#include <cmath>

#include "poegrasp/math/fast_exp.hpp"
#include "poegrasp/math/kernels.hpp"

using namespace poegrasp;

TEST(Kernels, BesselI1MatchesStdAcrossTheSwitch) {
  // The asymptotic branch starts at 500; it must agree with the direct value near there.
  for (double k : {450.0, 499.0, 501.0, 600.0}) {
    if (k < 700) {
      EXPECT_NEAR(logBesselI1(k), std::log(std::cyl_bessel_i(1.0, k)), 1e-9) << k;
    }
  }
  EXPECT_TRUE(std::isfinite(logBesselI1(5000.0)));
}

// The vMF density with C_4 integrates to 1 over S^3: Monte Carlo with uniform samples, the area of
// S^3 being 2 pi^2. At kappa = 200 the density is too peaked for uniform sampling; integrate in
// the angle instead: on S^3 the measure of {angle to mu in [t, t+dt]} is 4 pi sin^2(t) dt, t in [0, pi].
TEST(Kernels, AntipodalVmfIntegratesToOneOverS3) {
  for (double kappa : {1.0, 10.0, 200.0, 1000.0}) {
    const int n = 200000;
    double integral = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * M_PI / n;
      const double dot = std::cos(t);
      integral += std::exp(logVmfAntipodalFromDot(std::abs(dot), kappa)) * 4.0 * M_PI * std::sin(t) * std::sin(t) * (M_PI / n);
    }
    EXPECT_NEAR(integral, 1.0, 1e-6) << "kappa " << kappa;
  }
}

TEST(Kernels, AntipodalVmfIsSignInvariant) {
  Rng rng(9);
  for (int i = 0; i < 50; ++i) {
    const Quat mu = rng.uniformRotation(), q = rng.uniformRotation();
    const Quat mq(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_DOUBLE_EQ(logVmfAntipodal(q, mu, 200.0), logVmfAntipodal(mq, mu, 200.0));
  }
}

TEST(Kernels, UniformMonteCarloIntegralAtLowConcentration) {
  Rng rng(10);
  const Quat mu = rng.uniformRotation();
  const int n = 400000;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += std::exp(logVmfAntipodal(rng.uniformRotation(), mu, 5.0));
  // Mean density times the area 2 pi^2; relative standard error about 0.3 % here, bound 2 %.
  EXPECT_NEAR(s / n * 2.0 * M_PI * M_PI, 1.0, 0.02);
}

// Wood's sampler: E[|mu.q|] under vMF(kappa) on S^3 is A_4(kappa) = I_2(kappa) / I_1(kappa).
TEST(Kernels, VmfSamplesMatchTheDensity) {
  for (double kappa : {2.0, 50.0, 200.0, 1000.0}) {
    Rng rng(11);
    const Quat mu = rng.uniformRotation();
    const int n = 100000;
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += mu.coeffs().dot(sampleVmf(rng, mu, kappa).coeffs());
    const double expected = kappa < 600 ? std::cyl_bessel_i(2.0, kappa) / std::cyl_bessel_i(1.0, kappa)
                                         : 1.0 - 1.5 / kappa;  // large-kappa expansion of I_2/I_1
    const double mean = s / n;
    EXPECT_NEAR(mean, expected, std::max(2e-3 * (1.0 - expected) * 10, 1e-4)) << "kappa " << kappa;
  }
}

TEST(Kernels, GaussianSamplesMatchSigma) {
  Rng rng(12);
  const Vec3 mu(0.1, -0.2, 0.3);
  const int n = 100000;
  double s2 = 0;
  Vec3 m = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 x = sampleGaussian3(rng, mu, 0.005);
    m += x;
    s2 += (x - mu).squaredNorm();
  }
  EXPECT_LT((m / n - mu).norm(), 1e-4);
  EXPECT_NEAR(std::sqrt(s2 / (3 * n)), 0.005, 5e-5);
}

TEST(Kernels, GaussianIntegratesToOne) {
  // 1-D slice check of the normalisation: N_3 = product of three 1-D Gaussians.
  const double sigma = 0.005;
  double s = 0;
  const int n = 20000;
  const double h = 20 * sigma / n;
  for (int i = 0; i < n; ++i) {
    const double x = -10 * sigma + (i + 0.5) * h;
    s += std::exp(logGaussianIso(x * x, sigma, 1)) * h;
  }
  EXPECT_NEAR(s, 1.0, 1e-9);
}

TEST(Kernels, LogSumExpIsStable) {
  const double a[3] = {-1000.0, -1000.0, -1e308};
  EXPECT_NEAR(logSumExp(a, 3), -1000.0 + std::log(2.0), 1e-9);
  EXPECT_EQ(logSumExp(a, 0), -std::numeric_limits<double>::infinity());
}

// The inline exp of the query-density hot loop against std::exp over the range it serves
// (exponents of kernel terms: log weight - d2, from about -700 to 0).
TEST(FastExp, MatchesStdExpToAFewUlp) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double x = -707.0 * i / 200000.0;
    const double ref = std::exp(x), got = poegrasp::expNonPositive(x);
    worst = std::max(worst, std::abs(got - ref) / ref);
  }
  EXPECT_LT(worst, 1e-15);  // a few ulp (1 ulp = 1.1e-16 relative)
  EXPECT_EQ(poegrasp::expNonPositive(0.0), 1.0);
  EXPECT_EQ(poegrasp::expNonPositive(-800.0), 0.0);
  EXPECT_EQ(poegrasp::expNonPositive(std::nan("")), 0.0);
}

// The single-precision exp of Alg. 1's mixture weights against std::exp over the range it serves
// (terms relative to the largest: -80 to 0). Its degree-6 polynomial leaves 1.3e-7 relative and
// single precision's rounding of the argument and the result ~1e-7 more.
TEST(FastExp, SinglePrecisionMatchesStdExpTo3e7) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const float x = static_cast<float>(-80.0 * i / 200000.0);
    const double ref = std::exp(static_cast<double>(x)), got = poegrasp::expNonPositiveF(x);
    worst = std::max(worst, std::abs(got - ref) / ref);
  }
  EXPECT_LT(worst, 3e-7);
  EXPECT_GT(worst, 1e-9);  // it is the single-precision path
  EXPECT_EQ(poegrasp::expNonPositiveF(0.0f), 1.0f);
  // Below -80 (and NaN) the argument is -80: e^-80, never subnormal.
  EXPECT_NEAR(poegrasp::expNonPositiveF(-1000.0f), std::exp(-80.0), 1e-6 * std::exp(-80.0));
  EXPECT_NEAR(poegrasp::expNonPositiveF(std::nanf("")), std::exp(-80.0), 1e-6 * std::exp(-80.0));
  EXPECT_TRUE(std::isnormal(poegrasp::expNonPositiveF(-std::numeric_limits<float>::infinity())));
}
