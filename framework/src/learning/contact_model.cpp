#include "poegrasp/learning/contact_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/simd.hpp"
#include "poegrasp/math/fast_exp.hpp"

namespace poegrasp {

void ContactModelOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("contact model option '") + f + "': " + why); };
  if (!(cutoff > 0 && cutoff <= 0.1)) bad("cutoff", "must be in (0, 0.1] m");
  if (!(lambda >= 0 && std::isfinite(lambda))) bad("lambda", "must be >= 0");
  if (min_features < 1) bad("min_features", "must be >= 1");
  if (!(sigma_p > 0)) bad("sigma_p", "must be > 0");
  if (!(kappa_q > 0)) bad("kappa_q", "must be > 0");
  if (!(sigma_r_scale > 0)) bad("sigma_r_scale", "must be > 0");
  if (!(sigma_r_min > 0)) bad("sigma_r_min", "must be > 0");
}

namespace {
constexpr std::size_t kSumBlock = 64;  // kernels per block of sampleConditional's blocked sum
// The term t_j = log w_j + log N_2(r | r_j, s), with the log weights precomputed (no log per
// kernel); loops over j are branch-free and vectorise. No scratch storage: the terms are
// recomputed in each pass (cheaper than an allocation, and no thread-local state).
struct Terms {
  const double *r0, *r1, *log_w;
  double a0, a1, c, x0, x1;
  double operator()(std::size_t j) const {
    const double d0 = x0 - r0[j], d1 = x1 - r1[j];
    return log_w[j] + c - (a0 * d0 * d0 + a1 * d1 * d1);
  }
};
Terms makeTerms(const std::vector<double>& r0, const std::vector<double>& r1, const std::vector<double>& log_w,
                const Eigen::Vector2d& r, const Eigen::Vector2d& s) {
  return Terms{r0.data(), r1.data(), log_w.data(), 0.5 / (s[0] * s[0]), 0.5 / (s[1] * s[1]),
               -std::log(s[0]) - std::log(s[1]) - std::log(2.0 * M_PI), r[0], r[1]};
}
}  // namespace

ContactModel::ContactModel(int link, std::string link_name, std::vector<ContactKernel> kernels, KernelBandwidth bw)
    : link_(link), link_name_(std::move(link_name)), kernels_(std::move(kernels)), bw_(bw) {
  weight_sum_ = 0.0;
  for (const auto& k : kernels_) weight_sum_ += k.weight;
  if (weight_sum_ > 0)
    for (auto& k : kernels_) k.weight /= weight_sum_;
  prepare();
}

void ContactModel::prepare() {
  const std::size_t n = kernels_.size();
  r0_.resize(n);
  r1_.resize(n);
  log_w_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    r0_[j] = kernels_[j].r[0];
    r1_[j] = kernels_[j].r[1];
    log_w_[j] = std::log(kernels_[j].weight);
  }
  max_log_w_ = n ? *std::max_element(log_w_.begin(), log_w_.end()) : -std::numeric_limits<double>::infinity();
  r_mean_[0] = r_mean_[1] = 0.0;
  // sqrt(1 / (2 sigma_r^2)) per component: the quadratic of N_2 becomes a sum of two squares.
  for (int c = 0; c < 2; ++c) r_scale_[c] = std::sqrt(0.5) / bw_.sigma_r[c];
  log_peak_ = makeTerms(r0_, r1_, log_w_, Eigen::Vector2d::Zero(), bw_.sigma_r).c;
  for (std::size_t j = 0; j < n; ++j) {
    r_mean_[0] += r0_[j] / static_cast<double>(n);
    r_mean_[1] += r1_[j] / static_cast<double>(n);
  }
  // Padded to whole vectors of 16 with kernels of weight 0, so the scratch pass has no remainder
  // loops: a log weight of -inf never raises the maximum, and its term (e^-80 after
  // expNonPositiveF's clamp, 1e-35 of the largest) is far below the sum's rounding; the pick
  // never reaches it (it scans the n kernels only).
  const std::size_t np = (n + 15) / 16 * 16;
  r0f_.assign(np, 0.0f);
  r1f_.assign(np, 0.0f);
  log_wf_.assign(np, -INFINITY);
  for (std::size_t j = 0; j < n; ++j) {
    r0f_[j] = static_cast<float>(r_scale_[0] * (r0_[j] - r_mean_[0]));
    r1f_[j] = static_cast<float>(r_scale_[1] * (r1_[j] - r_mean_[1]));
    // >= -80 keeps the figure finite for any weight: a term this far down is dropped anyway.
    log_wf_[j] = static_cast<float>(std::max(-80.0, log_w_[j] - max_log_w_));
  }
}

ContactModel ContactModel::fromNormalised(int link, std::string link_name, std::vector<ContactKernel> kernels,
                                          KernelBandwidth bw, double weight_sum) {
  ContactModel m;
  m.link_ = link;
  m.link_name_ = std::move(link_name);
  m.kernels_ = std::move(kernels);
  m.bw_ = bw;
  m.weight_sum_ = weight_sum;
  m.prepare();
  return m;
}

double ContactModel::logDensity(const Pose& u, const Eigen::Vector2d& r) const {
  std::vector<double> terms(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j)
    terms[j] = std::log(kernels_[j].weight) + logKernel(u, r, kernels_[j].u, kernels_[j].r, bw_);
  return logSumExp(terms.data(), terms.size());
}



double ContactModel::logMarginal(const Eigen::Vector2d& r) const {
  const std::size_t n = kernels_.size();
  const Terms t = makeTerms(r0_, r1_, log_w_, r, bw_.sigma_r);
  double mx = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n; ++j) mx = std::max(mx, t(j));
  if (!std::isfinite(mx)) return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) sum += std::exp(t(j) - mx);
  return mx + std::log(sum);
}

double ContactModel::logMarginalReference(const Eigen::Vector2d& r) const {
  std::vector<double> terms(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j)
    terms[j] = std::log(kernels_[j].weight) + logGaussianDiag2(r, kernels_[j].r, bw_.sigma_r);
  return logSumExp(terms.data(), terms.size());
}

double ContactModel::logConditional(const Pose& u, const Eigen::Vector2d& r) const {
  return logDensity(u, r) - logMarginal(r);
}

POEGRASP_HOT_CLONES bool ContactModel::sampleConditional(const Eigen::Vector2d& r, Rng& rng, Pose& u,
                                                         double bandwidth_scale, double* log_marginal,
                                                         Scratch* scratch) const {
  // Eq. 7: the conditional is a mixture over kernels with weights w_j N_2(r | r_j) / M(r). The
  // terms are exponentiated relative to a shift, summed (the sum is also M(r), returned for
  // Alg. 1's weight), and the cumulative search stops at the pick (half the kernels on average).
  // The inline exp (arguments <= 0) replaces a libm call per kernel; this is most of Alg. 1's time.
  const std::size_t n = kernels_.size();
  if (n == 0) return false;
  // The pick and the kernel's perturbation, given the shifted weights' sum and the weights. With
  // `blocks` (the running totals of the sums of consecutive runs of kSumBlock weights, the last
  // being `sum`), the pick first finds its block, then scans the kernels of the block it stops in;
  // where rounding leaves x just above that block's own in-order sum, its last kernel is picked.
  // With `runs` (the single-precision terms themselves), whole runs of 16 within the block are
  // skipped by their sums (a short tree of adds instead of 16 dependent ones) before the scan,
  // which then covers one run.
  auto draw = [&](double shift, double sum, auto&& weight, const double* blocks, const float* runs) {
    if (log_marginal) *log_marginal = shift + std::log(sum);
    const double x = rng.uniform() * sum;
    double acc = 0.0;
    std::size_t lo = 0, hi = n;
    if (blocks) {
      const std::size_t nb = (n + kSumBlock - 1) / kSumBlock;
      std::size_t b = 0;
      while (b + 1 < nb && !(x < blocks[b])) ++b;  // independent compares, no chain of adds
      acc = b > 0 ? blocks[b - 1] : 0.0;
      lo = b * kSumBlock;
      hi = std::min(n, lo + kSumBlock);
    }
    std::size_t scan_end = hi;
    if (runs) {
      while (lo + 16 < hi) {
        const float* t = runs + lo;
        float h[8];
        for (int l = 0; l < 8; ++l) h[l] = t[l] + t[l + 8];
        const double s = static_cast<double>(((h[0] + h[4]) + (h[2] + h[6])) + ((h[1] + h[5]) + (h[3] + h[7])));
        if (x < acc + s) break;
        acc += s;
        lo += 16;
      }
      scan_end = std::min(hi, lo + 16);
    }
    // Where rounding leaves x just above the in-order sum of the run (or block) it stopped in,
    // that run's last kernel.
    std::size_t pick = scan_end - 1;
    for (std::size_t j = lo; j < scan_end; ++j) {
      acc += weight(j);
      if (x < acc) {
        pick = j;
        break;
      }
    }
    const ContactKernel& k = kernels_[pick];
    u = Pose(sampleGaussian3(rng, k.u.p, bw_.sigma_p), sampleVmf(rng, k.u.q, bw_.kappa_q));
    return true;
  };
  if (scratch) {
    // One exp per kernel, in single precision, kept. The exponents z_j = t_j - bound =
    // (log w_j - max log w) - quadratic are made first, from small figures (the log weights
    // relative to their maximum, the curvatures to their mean: single precision loses no digits
    // to large values that cancel), then shifted by their maximum (exact in any order, so the
    // 16-lane maximum is the same on every instruction set): the largest term is 1, and none
    // underflows that matters, however far r is from every kernel.
    // The log of the Gaussian's peak: kept from prepare() at scale 1 (three logs a draw saved).
    const double log_peak =
        bandwidth_scale == 1.0 ? log_peak_ : makeTerms(r0_, r1_, log_w_, r, bw_.sigma_r * bandwidth_scale).c;
    const double bound = max_log_w_ + log_peak;
    const std::size_t nb = (n + kSumBlock - 1) / kSumBlock;
    const std::size_t np = r0f_.size();  // n padded to whole vectors
    scratch->terms.resize(np);
    scratch->blocks.resize(nb);
    float* __restrict e = scratch->terms.data();
    double* block = scratch->blocks.data();
    // In units of the bandwidth at scale 1: a0 d0^2 + a1 d1^2 = (d0'^2 + d1'^2) / scale^2.
    const float x0 = static_cast<float>(r_scale_[0] * (r[0] - r_mean_[0])),
                x1 = static_cast<float>(r_scale_[1] * (r[1] - r_mean_[1]));
    const float inv_scale2 = static_cast<float>(1.0 / (bandwidth_scale * bandwidth_scale));
    // GCC's vector extension, in 8 lanes (one AVX2 register, two SSE ones, half an AVX-512 one):
    // the same elementwise operations on every instruction set. 16-lane vectors were lowered
    // through the stack without AVX-512 (2.7 us a draw on AVX2 against 0.57 us with AVX-512).
    const float* __restrict pr0 = r0f_.data();  // locals: the stores to e cannot move them
    const float* __restrict pr1 = r1f_.data();
    const float* __restrict plw = log_wf_.data();
    using F8 = float __attribute__((vector_size(32)));
    using F4 = float __attribute__((vector_size(16)));
    using D4 = double __attribute__((vector_size(32)));
    auto load = [](F8& v, const float* p) { std::memcpy(&v, p, sizeof v); };
    F8 vmax = F8{} - INFINITY;  // all -inf
    for (std::size_t j = 0; j < np; j += 8) {
      F8 p0, p1, w;
      load(p0, pr0 + j);
      load(p1, pr1 + j);
      load(w, plw + j);
      const F8 d0 = x0 - p0, d1 = x1 - p1;
      const F8 z = w - (d0 * d0 + d1 * d1) * inv_scale2;  // times 1 at scale 1: exact
      std::memcpy(e + j, &z, sizeof z);
      vmax = vmax > z ? vmax : z;
    }
    float zmax = vmax[0];  // the maximum is exact in any order
    for (int l = 1; l < 8; ++l) zmax = std::max(zmax, vmax[l]);
    // Not finite: r is (or the bandwidth makes the quadratic) infinite or NaN; the exact pass
    // below decides.
    if (std::isfinite(zmax)) {
      // The exps vectorise (core/simd.hpp's clones).
      for (std::size_t j = 0; j < np; ++j) e[j] = expNonPositiveF(e[j] - zmax);
      // Blocks of 64: sixteen running sums (lane j mod 16, four terms each: single precision keeps
      // them to ~2e-7; lanes 0-7 in lo, 8-15 in hi), added pairwise in double; then the blocks in
      // order in double. The order is written out, so every clone and thread count adds the same
      // numbers in the same order.
      double sum = 0.0;
      for (std::size_t b = 0; b < nb; ++b) {
        const std::size_t lo = b * kSumBlock, hi = std::min(np, lo + kSumBlock);
        F8 l0, l1, v;
        load(l0, e + lo);
        load(l1, e + lo + 8);
        for (std::size_t j = lo + 16; j < hi; j += 16) {
          load(v, e + j);
          l0 += v;
          load(v, e + j + 8);
          l1 += v;
        }
        // h[l] = lane[l] + lane[l + 8] (l < 8), q[l] = h[l] + h[l + 4], in double, as vectors.
        const F4 a0 = __builtin_shufflevector(l0, l0, 0, 1, 2, 3), a1 = __builtin_shufflevector(l0, l0, 4, 5, 6, 7);
        const F4 b0 = __builtin_shufflevector(l1, l1, 0, 1, 2, 3), b1 = __builtin_shufflevector(l1, l1, 4, 5, 6, 7);
        const D4 h0 = __builtin_convertvector(a0, D4) + __builtin_convertvector(b0, D4);
        const D4 h1 = __builtin_convertvector(a1, D4) + __builtin_convertvector(b1, D4);
        const D4 q = h0 + h1;
        block[b] = (q[0] + q[2]) + (q[1] + q[3]);
        sum += block[b];
        block[b] = sum;  // the running total: the same partial sums the pick's scan would add
      }
      // sum >= 1 (the largest term is e^0).
      return draw(bound + static_cast<double>(zmax), sum, [e](std::size_t j) { return static_cast<double>(e[j]); },
                  block, e);
    }
  }
  const Terms t = makeTerms(r0_, r1_, log_w_, r, bw_.sigma_r * bandwidth_scale);
  double mx = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n; ++j) mx = std::max(mx, t(j));
  if (!std::isfinite(mx)) return false;
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) sum += expNonPositive(t(j) - mx);
  return draw(mx, sum, [&](std::size_t j) { return expNonPositive(t(j) - mx); }, nullptr, nullptr);
}

bool ContactModel::sampleConditionalReference(const Eigen::Vector2d& r, Rng& rng, Pose& u, double bandwidth_scale) const {
  const Eigen::Vector2d sr = bw_.sigma_r * bandwidth_scale;
  std::vector<double> logw(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j)
    logw[j] = std::log(kernels_[j].weight) + logGaussianDiag2(r, kernels_[j].r, sr);
  const double total = logSumExp(logw.data(), logw.size());
  if (!std::isfinite(total)) return false;
  double x = rng.uniform(), acc = 0.0;
  std::size_t pick = kernels_.size() - 1;
  for (std::size_t j = 0; j < kernels_.size(); ++j) {
    acc += std::exp(logw[j] - total);
    if (x < acc) {
      pick = j;
      break;
    }
  }
  // Very small mixture weights underflow to exactly 0 in double; such an r matches no kernel.
  if (acc == 0.0) return false;
  const ContactKernel& k = kernels_[pick];
  u = Pose(sampleGaussian3(rng, k.u.p, bw_.sigma_p), sampleVmf(rng, k.u.q, bw_.kappa_q));
  return true;
}

double distanceToLink(const HandLink& link, const Pose& link_pose, const Vec3& point, Vec3* nearest) {
  const Vec3 local = link_pose.inverse().transform(point);
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_point = Vec3::Zero();
  for (const auto& piece : link.collision) {
    Vec3 c;
    const double d = std::abs(signedDistance(piece, local, &c));
    if (d < best) {
      best = d;
      best_point = c;
    }
  }
  if (nearest) *nearest = link_pose.transform(best_point);
  return best;
}

std::optional<ContactModel> learnContactModel(const Hand& hand, const std::vector<Pose>& link_poses, int link,
                                              const FeatureCloud& features, const ContactModelOptions& o) {
  o.validate();
  const HandDescription& desc = hand.description();
  if (link < 0 || link >= desc.numLinks()) throw InputError("contact model: link index out of range");
  const HandLink& L = desc.links[static_cast<std::size_t>(link)];
  if (!L.hasGeometry() || !L.contact) return std::nullopt;
  const Pose& s = link_poses[static_cast<std::size_t>(link)];
  std::vector<ContactKernel> kernels;
  std::vector<Eigen::Vector2d> curvatures;
  for (const SurfaceFeature& f : features.features) {
    // Cheap reject before the exact distance: the link is at most a few cm across.
    if ((f.p - s.p).squaredNorm() > 0.04) continue;
    Vec3 a;
    const double d = distanceToLink(L, s, f.p, &a);
    if (!(d < o.cutoff)) continue;  // Eq. 11 cut-off
    if (o.require_normal_facing && d > 1e-9 && f.normal().dot(a - f.p) < 0.0) continue;
    ContactKernel k;
    k.u = f.pose().inverse() * s;  // Eq. 12: u_ij = v_j^-1 o s_i
    k.r = f.r;
    k.weight = std::exp(-o.lambda * d * d);  // Eq. 11
    kernels.push_back(k);
    curvatures.push_back(f.r);
  }
  if (static_cast<int>(kernels.size()) < o.min_features) return std::nullopt;
  // Scott's rule for a 2-D Gaussian kernel: sigma = std * n^(-1/(d+4)), d = 2.
  const double n = static_cast<double>(curvatures.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), var = Eigen::Vector2d::Zero();
  for (const auto& r : curvatures) mean += r;
  mean /= n;
  for (const auto& r : curvatures) var += (r - mean).cwiseAbs2();
  var /= std::max(1.0, n - 1.0);
  KernelBandwidth bw;
  bw.sigma_p = o.sigma_p;
  bw.kappa_q = o.kappa_q;
  for (int c = 0; c < 2; ++c)
    bw.sigma_r[c] = std::max(o.sigma_r_min, o.sigma_r_scale * std::sqrt(var[c]) * std::pow(n, -1.0 / 6.0));
  return ContactModel(link, L.name, std::move(kernels), bw);
}

}  // namespace poegrasp
