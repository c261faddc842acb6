#include "local_refinement.hpp"

#include <algorithm>
#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace poegrasp::optimisers {

LocalParameterisation::LocalParameterisation(const Hand& hand, const Grasp& start, const LocalBounds& b)
    : hand_(hand), start_(start) {
  for (int i = 0; i < 3; ++i) {
    lower_.push_back(-b.position);
    upper_.push_back(b.position);
  }
  for (int i = 0; i < 3; ++i) {
    lower_.push_back(-b.rotation);
    upper_.push_back(b.rotation);
  }
  const auto& joints = hand.description().joints;
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    if (!joints[static_cast<std::size_t>(j)].independent()) continue;
    independent_.push_back(j);
    lower_.push_back(joints[static_cast<std::size_t>(j)].lower);
    upper_.push_back(joints[static_cast<std::size_t>(j)].upper);
  }
}

std::vector<double> LocalParameterisation::start() const {
  std::vector<double> x(lower_.size(), 0.0);
  for (std::size_t k = 0; k < independent_.size(); ++k) {
    const int j = independent_[k];
    x[6 + k] = std::clamp(start_.joints[j], lower_[6 + k], upper_[6 + k]);
  }
  return x;
}

Grasp LocalParameterisation::apply(const double* x) const {
  Grasp g = start_;
  g.wrist.p = start_.wrist.p + Vec3(x[0], x[1], x[2]);
  const Vec3 w(x[3], x[4], x[5]);
  const double angle = w.norm();
  const Quat dq = angle > 1e-12 ? Quat(Eigen::AngleAxisd(angle, w / angle)) : Quat::Identity();
  g.wrist.q = (dq * start_.wrist.q).normalized();
  Eigen::VectorXd q = start_.joints;
  for (std::size_t k = 0; k < independent_.size(); ++k) q[independent_[k]] = x[6 + k];
  g.joints = hand_.clampAndCouple(q);
  return g;
}

void LocalParameterisation::gradient(const double* x, const std::vector<double>& full, double* dx) const {
  for (int i = 0; i < 3; ++i) dx[i] = full[static_cast<std::size_t>(i)];
  // R(x) = exp([w]x) R0; exp([w + e]x) = exp([J_l(w) e]x) exp([w]x) to first order, so
  // df/dw = J_l(w)^T df/dw_world, J_l(w) = I + (1 - cos t) / t^2 W + (t - sin t) / t^3 W^2.
  const Vec3 w(x[3], x[4], x[5]);
  const Vec3 gw(full[3], full[4], full[5]);
  const double t = w.norm();
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  if (t > 1e-8) J += (1 - std::cos(t)) / (t * t) * W + (t - std::sin(t)) / (t * t * t) * W * W;
  else J += 0.5 * W + W * W / 6.0;
  const Vec3 g = J.transpose() * gw;
  for (int i = 0; i < 3; ++i) dx[3 + i] = g[i];
  const auto& joints = hand_.description().joints;
  Eigen::VectorXd q = start_.joints;
  for (std::size_t k = 0; k < independent_.size(); ++k) q[independent_[k]] = x[6 + k];
  for (std::size_t k = 0; k < independent_.size(); ++k) {
    const int i = independent_[k];
    double d = full[6 + static_cast<std::size_t>(i)];
    for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
      const HandJoint& J2 = joints[static_cast<std::size_t>(j)];
      if (J2.mimic_of != i) continue;
      const double v = J2.multiplier * q[i] + J2.offset;
      if (v > J2.lower && v < J2.upper) d += J2.multiplier * full[6 + static_cast<std::size_t>(j)];
    }
    dx[6 + k] = d;
  }
}

std::vector<std::size_t> refinementOrder(const Objective& objective, std::vector<Grasp>& grasps, int max_candidates) {
  objective.evaluateLikelihood(grasps);
  std::vector<std::size_t> order(grasps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return grasps[a].log_likelihood > grasps[b].log_likelihood; });
  if (max_candidates > 0 && order.size() > static_cast<std::size_t>(max_candidates))
    order.resize(static_cast<std::size_t>(max_candidates));
  return order;
}

double logLikelihoodOf(const Objective& objective, Grasp& g, Objective::Cache* cache) {
  std::vector<Grasp> one{g};
  if (cache)  // no floor, no table rejection: exactly evaluateLikelihood's values
    objective.evaluateLikelihoodAbove(one, {-std::numeric_limits<double>::infinity()}, {0}, *cache);
  else
    objective.evaluateLikelihood(one);
  g = one[0];
  return g.log_likelihood;
}

double logLikelihoodGradientOf(const Objective& objective, const LocalParameterisation& param, const double* x, Grasp& g,
                               Objective::Cache* cache, std::vector<double>& world, std::vector<double>& dx) {
  const double v = objective.likelihoodGradient(g, cache, world);
  dx.resize(static_cast<std::size_t>(param.size()));
  param.gradient(x, world, dx.data());
  return v;
}

}  // namespace poegrasp::optimisers
