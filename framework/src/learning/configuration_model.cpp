#include "poegrasp/learning/configuration_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/simd.hpp"
#include "poegrasp/math/fast_exp.hpp"
#include "poegrasp/math/kernels.hpp"

namespace poegrasp {

namespace {
// Kernels per leaf of the ball tree. Evenly spaced leaves cost O(1) a kernel, so a leaf can be
// long; a long leaf prunes less. configuration/ball_tree (bench/micro) took 1.6 us with leaves
// of 8 and a distance and an exp per kernel; with the recurrence and the vectorised exps, 0.79,
// 0.70 and 0.70 us with leaves of 16, 32 and 64 (docs/performance.md, "Update 8").
constexpr std::uint32_t kLeaf = 32;
}  // namespace

void ConfigurationModelOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("configuration model option '") + f + "': " + why); };
  if (num_kernels < 2 || num_kernels > 100000) bad("num_kernels", "must be in [2, 100000]");
  if (!(beta > 0 && beta <= 10)) bad("beta", "must be in (0, 10]");
  if (!(sigma > 0 && sigma <= 1)) bad("sigma", "must be in (0, 1] rad");
  if (!(alpha >= 0 && std::isfinite(alpha))) bad("alpha", "must be >= 0");
}

ConfigurationModel::ConfigurationModel(std::vector<Eigen::VectorXd> kernels, std::vector<double> weights, double sigma,
                                       Eigen::VectorXd grasp, bool normalised)
    : kernels_(std::move(kernels)), weights_(std::move(weights)), sigma_(sigma), grasp_(std::move(grasp)) {
  double total = 0.0;
  for (double w : weights_) total += w;
  if (!(total > 0)) throw InputError("configuration model: weights sum to zero");
  cumulative_.resize(weights_.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < weights_.size(); ++i) {
    if (!normalised) weights_[i] /= total;
    acc += weights_[i];
    cumulative_[i] = acc;
  }
  buildIndex();
}

void ConfigurationModel::buildIndex() {
  const std::size_t d = static_cast<std::size_t>(dimension()), n = kernels_.size();
  for (const auto& k : kernels_)
    if (static_cast<std::size_t>(k.size()) != d) throw InputError("configuration model: kernel and grasp dimensions differ");
  flat_.resize(n * d);
  log_w_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < d; ++i) flat_[j * d + i] = kernels_[j][static_cast<Eigen::Index>(i)];
    log_w_[j] = std::log(weights_[j]);  // -inf for a zero weight: never the best, never summed
  }
  inv2s2_ = 0.5 / (sigma_ * sigma_);
  log_norm_ = -static_cast<double>(d) * (std::log(sigma_) + 0.5 * std::log(2.0 * M_PI));
  balls_.clear();
  centres_.clear();
  deltas_.clear();
  if (n > 0) buildBall(0, static_cast<std::uint32_t>(n));
  // Runs: greedily, each as long as its kernels stay within 1e-12 rad a joint of the line
  // through its first two (the leaves' test above; replacing the kernels by the line moves a
  // term by less than 1e-8).
  runs_.clear();
  for (std::size_t b = 0; b < n && runs_.size() <= kMaxRuns;) {
    Run r;
    r.begin = static_cast<std::uint32_t>(b);
    r.delta = static_cast<std::uint32_t>(deltas_.size());
    deltas_.resize(deltas_.size() + d, 0.0);
    double* dl = deltas_.data() + r.delta;
    std::size_t e = b + 1;
    if (e < n) {
      for (std::size_t i = 0; i < d; ++i) dl[i] = flat_[e * d + i] - flat_[b * d + i];
      while (e < n) {
        bool on = true;
        for (std::size_t i = 0; on && i < d; ++i)
          on = std::abs(flat_[e * d + i] - (flat_[b * d + i] + static_cast<double>(e - b) * dl[i])) <= 1e-12;
        if (!on) break;
        ++e;
      }
    }
    if (e == b + 1) std::fill(dl, dl + d, 0.0);  // a single kernel
    r.size = static_cast<std::uint32_t>(e - b);
    r.delta2 = 0.0;
    for (std::size_t i = 0; i < d; ++i) r.delta2 += dl[i] * dl[i];
    r.max_log_w = -std::numeric_limits<double>::infinity();
    for (std::size_t j = b; j < e; ++j) r.max_log_w = std::max(r.max_log_w, log_w_[j]);
    runs_.push_back(r);
    b = e;
  }
  if (runs_.size() > kMaxRuns) runs_.clear();
}

namespace {
// Adds the terms t[0..m) to (best, sum), sum being the sum of e^{t - best} over the terms kept:
// a new best rescales the sum once; the exps of the terms within kPruneLog of the best are taken
// in one loop that vectorises (expNonPositive has no branches) and added in order.
inline void addTerms(const double* t, std::uint32_t m, double prune, double& best, double& sum) {
  if (m == 0) return;
  double x[64];
  double mx = t[0];
  for (std::uint32_t j = 1; j < m; ++j) mx = std::max(mx, t[j]);
  if (mx > best) {
    sum = sum > 0 ? sum * std::exp(best - mx) : 0.0;
    best = mx;
  }
  const double lo = best - prune;
  for (std::uint32_t j = 0; j < m; ++j) x[j] = t[j] >= lo ? expNonPositive(t[j] - best) : 0.0;
  for (std::uint32_t j = 0; j < m; ++j) sum += x[j];
}
}  // namespace

[[gnu::always_inline]] inline double ConfigurationModel::nearestRunTerm(const Run& run, const RunSpot& at) const {
  const double j0 = run.delta2 > 0 ? at.e0 / run.delta2 : 0.0;
  const std::uint32_t jn = static_cast<std::uint32_t>(std::clamp(std::nearbyint(j0), 0.0, static_cast<double>(run.size - 1)));
  return log_w_[run.begin + jn] - runDistance2(run, at, jn) * inv2s2_;
}

[[gnu::always_inline]] inline bool ConfigurationModel::runWindow(const Run& run, const RunSpot& at, double best, std::uint32_t& lo,
                                   std::uint32_t& hi) const {
  lo = 0;
  hi = run.size - 1;
  if (!(run.delta2 > 0 && run.size > 1) || best == -std::numeric_limits<double>::infinity()) return true;
  // s(j) = s_c + |delta|^2 (j - j0)^2 with s_c the line's least distance: the terms that can be
  // within kPruneLog of the best have (j - j0)^2 <= (S - s_c) / |delta|^2.
  const double j0 = at.e0 / run.delta2;
  const double S = (run.max_log_w - (best - kPruneLog)) / inv2s2_;
  const double sc = std::max(0.0, at.s0 - at.e0 * j0);
  const double w = std::sqrt(std::max(0.0, S - sc) / run.delta2) + 1.0;
  const double a = std::max(0.0, std::floor(j0 - w)), b = std::min(static_cast<double>(hi), std::ceil(j0 + w));
  if (a > b) return false;
  lo = static_cast<std::uint32_t>(a);
  hi = static_cast<std::uint32_t>(b);
  return true;
}

// Compiled for AVX2 and AVX-512 as well (core/simd.hpp).
POEGRASP_HOT_CLONES double ConfigurationModel::logDensityRuns(const double* q) const {
  // Per run: least squared distance at j = e0 / |delta|^2 (clamped to the run), so no term of the
  // run exceeds max_log_w - s_min / (2 sigma^2): the runs are visited best bound first.
  struct Item {
    double bound;
    RunSpot at;
    std::uint32_t run;
  };
  Item items[kMaxRuns];
  std::size_t count = 0;
  const std::size_t d = static_cast<std::size_t>(dimension());
  for (std::uint32_t r = 0; r < runs_.size(); ++r) {
    const Run& run = runs_[r];
    // Written out here and in gradientRuns: the loop as a shared function measured 15-20 %
    // slower here (configuration/ball_tree, 205 against 175 ns).
    const double* k = flat_.data() + static_cast<std::size_t>(run.begin) * d;
    const double* dl = deltas_.data() + run.delta;
    double s0 = 0.0, e0 = 0.0;
    for (std::size_t i = 0; i < d; ++i) {
      const double x = q[i] - k[i];
      s0 += x * x;
      e0 += x * dl[i];
    }
    const RunSpot at{s0, e0};
    double smin = at.s0;
    if (run.delta2 > 0) {
      const double j = std::clamp(at.e0 / run.delta2, 0.0, static_cast<double>(run.size - 1));
      smin = at.s0 - j * (2.0 * at.e0 - j * run.delta2);
    }
    // Rounding margin: the bound must never exclude a term the exact distance would keep.
    smin = std::max(0.0, smin - 1e-12 * (1.0 + at.s0));
    Item it{run.max_log_w - smin * inv2s2_, at, r};
    std::size_t pos = count++;
    for (; pos > 0 && items[pos - 1].bound < it.bound; --pos) items[pos] = items[pos - 1];
    items[pos] = it;
  }
  double best = -std::numeric_limits<double>::infinity(), sum = 0.0;
  for (std::size_t n = 0; n < count; ++n) {
    const Item& it = items[n];
    if (it.bound < best - kPruneLog) break;  // sorted: no later run can reach the window either
    const Run& run = runs_[it.run];
    if (best == -std::numeric_limits<double>::infinity() && run.delta2 > 0 && run.size > 1) {
      // The first run: its term nearest the least distance sets a best to prune against.
      const double t = nearestRunTerm(run, it.at);
      addTerms(&t, 1, kPruneLog, best, sum);
      sum = 0.0;  // counted again below, in order
    }
    std::uint32_t lo, hi;
    if (!runWindow(run, it.at, best, lo, hi)) continue;
    const double* lw = log_w_.data() + run.begin;
    double t[64];
    for (std::uint32_t j = lo; j <= hi;) {
      const std::uint32_t m = std::min<std::uint32_t>(64, hi - j + 1);
      for (std::uint32_t c = 0; c < m; ++c) t[c] = lw[j + c] - runDistance2(run, it.at, static_cast<double>(j + c)) * inv2s2_;
      addTerms(t, m, kPruneLog, best, sum);
      j += m;
    }
  }
  if (!(sum > 0)) return -std::numeric_limits<double>::infinity();
  return log_norm_ + best + std::log(sum);
}

int ConfigurationModel::buildBall(std::uint32_t begin, std::uint32_t end) {
  // Runs of consecutive kernels: the learned kernels are ordered along gamma (Eq. 14), so a run
  // is a compact segment and its bounding ball is tight. Any order stays correct, only slower.
  const std::size_t d = static_cast<std::size_t>(dimension());
  const int id = static_cast<int>(balls_.size());
  balls_.push_back(Ball{});
  Ball b;
  b.begin = begin;
  b.end = end;
  b.centre = static_cast<std::uint32_t>(centres_.size());
  centres_.resize(centres_.size() + d, 0.0);
  double* c = centres_.data() + b.centre;
  b.max_log_w = -std::numeric_limits<double>::infinity();
  for (std::uint32_t j = begin; j < end; ++j) {
    for (std::size_t i = 0; i < d; ++i) c[i] += flat_[j * d + i];
    b.max_log_w = std::max(b.max_log_w, log_w_[j]);
  }
  for (std::size_t i = 0; i < d; ++i) c[i] /= (end - begin);
  double r2 = 0.0;
  for (std::uint32_t j = begin; j < end; ++j) {
    double s = 0.0;
    for (std::size_t i = 0; i < d; ++i) s += (flat_[j * d + i] - c[i]) * (flat_[j * d + i] - c[i]);
    r2 = std::max(r2, s);
  }
  // Rounding margin: the bound must never exclude a kernel the exact distance would keep.
  b.radius = std::sqrt(r2) * (1.0 + 1e-12) + 1e-15;
  if (end - begin > kLeaf) {
    const std::uint32_t mid = begin + (end - begin) / 2;
    b.left = buildBall(begin, mid);
    b.right = buildBall(mid, end);
  } else if (end - begin >= 3) {
    // Evenly spaced on a line to within 1e-12 rad a joint? Replacing the kernels by that line
    // moves a squared distance by at most 2 |q - k| sqrt(D) 1e-12, below 1e-8 in a term that is
    // not pruned (|q - k| < 0.2 rad at sigma = pi/200): far inside logDensity's 1e-7.
    const std::uint32_t m = end - begin;
    std::vector<double> delta(d);
    for (std::size_t i = 0; i < d; ++i) delta[i] = (flat_[(end - 1) * d + i] - flat_[begin * d + i]) / (m - 1);
    bool affine = true;
    for (std::uint32_t j = 1; affine && j + 1 < m; ++j)
      for (std::size_t i = 0; i < d; ++i)
        if (std::abs(flat_[(begin + j) * d + i] - (flat_[begin * d + i] + j * delta[i])) > 1e-12) {
          affine = false;
          break;
        }
    if (affine) {
      b.delta = static_cast<std::uint32_t>(deltas_.size());
      b.delta2 = 0.0;
      for (double x : delta) b.delta2 += x * x;
      deltas_.insert(deltas_.end(), delta.begin(), delta.end());
    }
  }
  balls_[static_cast<std::size_t>(id)] = b;
  return id;
}

double ConfigurationModel::logDensity(const Eigen::VectorXd& q) const {
  if (q.size() != dimension()) throw InputError("configuration model: joint vector has the wrong size");
  return logDensity(q.data());
}

// Compiled for AVX2 and AVX-512 as well (core/simd.hpp), with the same values.
POEGRASP_HOT_CLONES double ConfigurationModel::logDensity(const double* q) const {
  if (balls_.empty()) return -std::numeric_limits<double>::infinity();
  if (!runs_.empty()) return logDensityRuns(q);
  const std::size_t d = static_cast<std::size_t>(dimension());
  // Branch and bound: best = the largest term seen; sum = sum of exp(term - best).
  double best = -std::numeric_limits<double>::infinity(), sum = 0.0;
  struct Item {
    std::int32_t node;
    double bound;  // upper bound of any term in the node
  };
  Item stack[64];
  int top = 0;
  auto bound = [&](const Ball& b) {
    const double* c = centres_.data() + b.centre;
    double s = 0.0;
    for (std::size_t i = 0; i < d; ++i) s += (q[i] - c[i]) * (q[i] - c[i]);
    const double gap = std::max(0.0, std::sqrt(s) - b.radius);
    return b.max_log_w - gap * gap * inv2s2_;
  };
  stack[top++] = Item{0, bound(balls_[0])};
  while (top > 0) {
    const Item it = stack[--top];
    if (it.bound < best - kPruneLog) continue;
    const Ball& b = balls_[static_cast<std::size_t>(it.node)];
    if (b.left < 0) {
      // The leaf's terms first (no exps), then addTerms.
      const std::uint32_t m = b.end - b.begin;
      double t[kLeaf];
      if (b.delta != kNone) {
        // q - k_{j+1} = (q - k_j) - delta: with s_j = |q - k_j|^2 and e_j = (q - k_j).delta,
        // s_{j+1} = s_j - 2 e_j + |delta|^2 and e_{j+1} = e_j - |delta|^2.
        const double* k = flat_.data() + static_cast<std::size_t>(b.begin) * d;
        const double* dl = deltas_.data() + b.delta;
        double s = 0.0, e = 0.0;
        for (std::size_t i = 0; i < d; ++i) {
          const double r = q[i] - k[i];
          s += r * r;
          e += r * dl[i];
        }
        for (std::uint32_t j = 0; j < m; ++j) {
          t[j] = log_w_[b.begin + j] - std::max(0.0, s) * inv2s2_;
          s += b.delta2 - 2.0 * e;
          e -= b.delta2;
        }
      } else {
        for (std::uint32_t j = 0; j < m; ++j) {
          const double* k = flat_.data() + static_cast<std::size_t>(b.begin + j) * d;
          double s = 0.0;
          for (std::size_t i = 0; i < d; ++i) s += (q[i] - k[i]) * (q[i] - k[i]);
          t[j] = log_w_[b.begin + j] - s * inv2s2_;
        }
      }
      addTerms(t, m, kPruneLog, best, sum);
      continue;
    }
    const double bl = bound(balls_[static_cast<std::size_t>(b.left)]);
    const double br = bound(balls_[static_cast<std::size_t>(b.right)]);
    // Push the more promising child last so it is expanded first.
    if (bl > br) {
      stack[top++] = Item{b.right, br};
      stack[top++] = Item{b.left, bl};
    } else {
      stack[top++] = Item{b.left, bl};
      stack[top++] = Item{b.right, br};
    }
  }
  if (!(sum > 0)) return -std::numeric_limits<double>::infinity();
  return log_norm_ + best + std::log(sum);
}

double ConfigurationModel::logDensityReference(const Eigen::VectorXd& q) const {
  const int d = dimension();
  std::vector<double> terms(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j)
    terms[j] = std::log(weights_[j]) + logGaussianIso((q - kernels_[j]).squaredNorm(), sigma_, d);
  return logSumExp(terms.data(), terms.size());
}

double ConfigurationModel::logDensityGradient(const double* q, double* grad) const {
  if (!runs_.empty()) return gradientRuns(q, grad);
  const std::size_t d = static_cast<std::size_t>(dimension()), n = kernels_.size();
  thread_local std::vector<double> terms;
  terms.resize(n);
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n; ++j) {
    const double* k = flat_.data() + j * d;
    double d2 = 0.0;
    for (std::size_t i = 0; i < d; ++i) d2 += (q[i] - k[i]) * (q[i] - k[i]);
    terms[j] = log_w_[j] - inv2s2_ * d2;
    top = std::max(top, terms[j]);
  }
  for (std::size_t i = 0; i < d; ++i) grad[i] = 0.0;
  if (!std::isfinite(top)) return top;
  // Terms more than 40 nats below the largest add less than K_C e^-40 (4e-15 for K_C = 1000)
  // relative to the sum and its gradient: skipped, so only the few near kernels cost an exp.
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    if (terms[j] < top - 40.0) continue;
    const double s = std::exp(terms[j] - top);
    const double* k = flat_.data() + j * d;
    sum += s;
    for (std::size_t i = 0; i < d; ++i) grad[i] -= s * (q[i] - k[i]);
  }
  const double scale = 2.0 * inv2s2_ / sum;  // 1 / (sigma^2 sum)
  for (std::size_t i = 0; i < d; ++i) grad[i] *= scale;
  return log_norm_ + top + std::log(sum);
}

// logDensityGradient over the runs: the windows of logDensityRuns, and per run the sums A = sum
// x_j and B = sum j x_j of its terms' weights x_j = e^{t_j - best}, so that its share of
// sum_j x_j (q - k_j) is A (q - k_begin) - B delta (k_j = k_begin + j delta): O(D) a run, O(1) a
// kernel of the window. The terms left out are more than kPruneLog below the best.
POEGRASP_HOT_CLONES double ConfigurationModel::gradientRuns(const double* q, double* grad) const {
  const std::size_t d = static_cast<std::size_t>(dimension());
  for (std::size_t i = 0; i < d; ++i) grad[i] = 0.0;
  double best = -std::numeric_limits<double>::infinity(), sum = 0.0;
  for (const Run& run : runs_) {
    // Every run's window against the best so far or its own nearest term (no ordering: the value
    // of logDensityGradient need not be logDensity's to the bit, only within its tolerance).
    const double* k = flat_.data() + static_cast<std::size_t>(run.begin) * d;
    const double* dl = deltas_.data() + run.delta;
    double s0 = 0.0, e0 = 0.0;
    for (std::size_t i = 0; i < d; ++i) {
      const double x = q[i] - k[i];
      s0 += x * x;
      e0 += x * dl[i];
    }
    const RunSpot at{s0, e0};
    std::uint32_t lo, hi;
    if (!runWindow(run, at, std::max(best, nearestRunTerm(run, at)), lo, hi)) continue;
    const double* lw = log_w_.data() + run.begin;
    double A = 0.0, B = 0.0;
    for (std::uint32_t j = lo; j <= hi; ++j) {
      const double t = lw[j] - runDistance2(run, at, static_cast<double>(j)) * inv2s2_;
      if (t > best) {
        const double f = sum > 0 ? std::exp(best - t) : 0.0;
        sum *= f;
        A *= f;
        B *= f;
        for (std::size_t i = 0; i < d; ++i) grad[i] *= f;
        best = t;
      }
      if (t < best - kPruneLog) continue;
      const double x = std::exp(t - best);
      sum += x;
      A += x;
      B += x * j;
    }
    for (std::size_t i = 0; i < d; ++i) grad[i] -= A * (q[i] - k[i]) - B * dl[i];
  }
  if (!(sum > 0)) {
    for (std::size_t i = 0; i < d; ++i) grad[i] = 0.0;
    return -std::numeric_limits<double>::infinity();
  }
  const double scale = 2.0 * inv2s2_ / sum;  // 1 / (sigma^2 sum)
  for (std::size_t i = 0; i < d; ++i) grad[i] *= scale;
  return log_norm_ + best + std::log(sum);
}

Eigen::VectorXd ConfigurationModel::sample(Rng& rng) const {
  const double x = rng.uniform();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), x);
  const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), kernels_.size() - 1);
  Eigen::VectorXd q = kernels_[j];
  for (int i = 0; i < q.size(); ++i) q[i] += sigma_ * rng.normal();
  return q;
}

ConfigurationModel learnConfigurationModel(const Hand& hand, const Eigen::VectorXd& pregrasp, const Eigen::VectorXd& grasp,
                                           const ConfigurationModelOptions& o) {
  o.validate();
  const int d = hand.description().numJoints();
  if (pregrasp.size() != d || grasp.size() != d)
    throw InputError("configuration model: joint vectors must have " + std::to_string(d) + " entries");
  std::vector<Eigen::VectorXd> kernels;
  std::vector<double> weights;
  kernels.reserve(static_cast<std::size_t>(o.num_kernels));
  for (int k = 0; k < o.num_kernels; ++k) {
    const double gamma = -o.beta + 2.0 * o.beta * k / (o.num_kernels - 1);
    // Eq. 14; gamma < 0 extrapolates past the grasp, clamped to the joint limits.
    const Eigen::VectorXd h = hand.clampAndCouple((1.0 - gamma) * grasp + gamma * pregrasp);
    const double w = o.weight == ConfigurationModelOptions::Weight::Paper ? std::exp(-o.alpha * (h - grasp).squaredNorm())
                                                                           : std::exp(-std::abs(gamma));
    kernels.push_back(h);
    weights.push_back(w);
  }
  return ConfigurationModel(std::move(kernels), std::move(weights), o.sigma, grasp);
}

}  // namespace poegrasp
