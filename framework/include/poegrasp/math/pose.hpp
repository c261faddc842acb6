// SE(3) poses: a position and a unit quaternion. Quaternions are stored by Eigen as (x, y, z, w)
// internally; every user-facing text (JSON, CLI) states them as (w, x, y, z). q and -q are the same
// rotation: every comparison and distance here is sign-invariant.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace poegrasp {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

/// A rigid transform x -> q x + p (Sec. 3.1: a pose v = (p, q) in SE(3)).
struct Pose {
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();

  Pose() = default;
  Pose(const Vec3& position, const Quat& rotation) : p(position), q(rotation) {}

  static Pose identity() { return Pose(); }
  static Pose fromMatrix(const Eigen::Matrix4d& m) {
    return Pose(m.block<3, 1>(0, 3), Quat(Mat3(m.block<3, 3>(0, 0))).normalized());
  }

  /// Composition (the paper's o operator): (a * b).transform(x) == a.transform(b.transform(x)).
  Pose operator*(const Pose& b) const { return Pose(p + q * b.p, (q * b.q).normalized()); }
  /// Inverse, v^-1 = (-q^-1 p, q^-1) as in Eq. 12.
  Pose inverse() const {
    const Quat qi = q.conjugate();
    return Pose(-(qi * p), qi);
  }
  Vec3 transform(const Vec3& x) const { return q * x + p; }
  Mat3 rotation() const { return q.toRotationMatrix(); }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 3>(0, 0) = rotation();
    m.block<3, 1>(0, 3) = p;
    return m;
  }
  bool isFinite() const { return p.allFinite() && q.coeffs().allFinite(); }
};

/// |<a, b>|: 1 for the same rotation, whatever the signs of a and b.
inline double quatAbsDot(const Quat& a, const Quat& b) { return std::abs(a.coeffs().dot(b.coeffs())); }

/// 1 - |<a, b>| in [0, 1]: the orientation distance of the original code (0 for equal rotations).
inline double quatDistance(const Quat& a, const Quat& b) { return 1.0 - std::min(1.0, quatAbsDot(a, b)); }

/// Geodesic angle between two rotations in [0, pi], sign-invariant.
inline double quatAngle(const Quat& a, const Quat& b) { return 2.0 * std::acos(std::min(1.0, quatAbsDot(a, b))); }

/// Canonical sign (w >= 0), so that equal rotations print equally.
inline Quat quatCanonical(const Quat& q) {
  return q.w() < 0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

/// A right-handed rotation whose columns are the frame axes x, y = z cross x, z (Sec. 3.2 frame).
/// x is orthogonalised against z first; both need not be unit.
inline Mat3 frameFromZX(const Vec3& z_axis, const Vec3& x_hint) {
  const Vec3 z = z_axis.normalized();
  Vec3 x = x_hint - x_hint.dot(z) * z;
  if (x.squaredNorm() < 1e-20) x = z.unitOrthogonal();
  x.normalize();
  Mat3 r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

}  // namespace poegrasp
