#include <gtest/gtest.h>

#include "poegrasp/math/pose.hpp"
#include "poegrasp/math/random.hpp"

using namespace poegrasp;

TEST(Pose, CompositionMatchesMatrices) {
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    Pose a(Vec3(rng.normal(), rng.normal(), rng.normal()), rng.uniformRotation());
    Pose b(Vec3(rng.normal(), rng.normal(), rng.normal()), rng.uniformRotation());
    const Eigen::Matrix4d m = a.matrix() * b.matrix();
    EXPECT_LT(((a * b).matrix() - m).norm(), 1e-12);
    const Vec3 x(rng.normal(), rng.normal(), rng.normal());
    EXPECT_LT(((a * b).transform(x) - a.transform(b.transform(x))).norm(), 1e-12);
  }
}

TEST(Pose, InverseIsIdentity) {
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    Pose a(Vec3(rng.normal(), rng.normal(), rng.normal()), rng.uniformRotation());
    const Pose e = a * a.inverse();
    EXPECT_LT(e.p.norm(), 1e-12);
    EXPECT_NEAR(quatAbsDot(e.q, Quat::Identity()), 1.0, 1e-12);
    const Pose f = a.inverse() * a;
    EXPECT_LT(f.p.norm(), 1e-12);
  }
}

TEST(Pose, QuaternionSignIsIrrelevant) {
  Rng rng(3);
  const Quat q = rng.uniformRotation();
  const Quat mq(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(quatDistance(q, mq), 0.0, 1e-15);
  EXPECT_NEAR(quatAngle(q, mq), 0.0, 1e-6);
  EXPECT_LT((q.toRotationMatrix() - mq.toRotationMatrix()).norm(), 1e-14);
  EXPECT_GE(quatCanonical(mq).w(), 0.0);
}

TEST(Pose, FrameFromZXIsRightHandedOrthonormal) {
  Rng rng(4);
  for (int i = 0; i < 100; ++i) {
    const Mat3 r = frameFromZX(rng.unitVector(), rng.unitVector());
    EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  }
}

TEST(Rng, StreamsAreReproducibleAndDistinct) {
  Rng a(42, 7), b(42, 7), c(42, 8);
  for (int i = 0; i < 10; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Rng, NormalMoments) {
  Rng rng(5);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    s += x;
    s2 += x * x;
  }
  // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032; 5 sigma bounds.
  EXPECT_NEAR(s / n, 0.0, 0.011);
  EXPECT_NEAR(s2 / n, 1.0, 0.016);
}
