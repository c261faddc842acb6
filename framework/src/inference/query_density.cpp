#include "poegrasp/inference/query_density.hpp"

#include <algorithm>
#include <cmath>

#include "poegrasp/core/error.hpp"
#include "poegrasp/math/fast_exp.hpp"

namespace poegrasp {

void QueryDensityOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("query density option '") + f + "': " + why); };
  if (num_kernels < 1 || num_kernels > 1000000) bad("num_kernels", "must be in [1, 1000000]");
  if (!(sigma_p_min > 0 && sigma_p_max >= sigma_p_min)) bad("sigma_p_min", "need 0 < sigma_p_min <= sigma_p_max");
  if (!(cutoff > 0 && cutoff <= 700)) bad("cutoff", "must be in (0, 700]");
  if (max_retries < 1) bad("max_retries", "must be >= 1");
  if (max_widenings < 0) bad("max_widenings", "must be >= 0");
  if (!(object_sigma_p > 0) || !(object_kappa_q > 0) || !(object_sigma_r > 0)) bad("object_sigma_p", "object bandwidths must be > 0");
}

QueryDensity::QueryDensity(int link, std::vector<Pose> kernels, std::vector<double> raw_weights, double sigma_p,
                           double kappa, double cutoff, bool normalised)
    : link_(link), poses_(std::move(kernels)), weights_(std::move(raw_weights)), sigma_p_(sigma_p), kappa_(kappa),
      cutoff_(cutoff) {
  if (poses_.size() != weights_.size() || poses_.empty()) throw InternalError("query density: bad kernel arrays");
  raw_weight_sum_ = 0.0;
  for (double w : weights_) raw_weight_sum_ += w;
  if (!(raw_weight_sum_ > 0)) throw InternalError("query density: weights sum to zero");
  log_weights_.resize(weights_.size());
  cumulative_.resize(weights_.size());
  double acc = 0.0;
  for (std::size_t j = 0; j < weights_.size(); ++j) {
    weights_[j] /= raw_weight_sum_;
    log_weights_[j] = std::log(weights_[j]);
    acc += weights_[j];
    cumulative_[j] = acc;
  }
  log_norm_ = normalised ? -3.0 * (std::log(sigma_p_) + 0.5 * std::log(2.0 * M_PI)) + logVmfC4(kappa_) + kappa_ - std::log(2.0)
                         : 0.0;
  floor_log_ = log_norm_ - std::log(static_cast<double>(poses_.size())) - cutoff_;
  buildGrid();
}

void QueryDensity::buildGrid() {
  // A kernel can pass the cut-off only if its position term alone does:
  // |dp|^2 / (2 sigma^2) <= cutoff, i.e. |dp| <= r = sigma sqrt(2 cutoff).
  // With cells of side r / 2 the kernels within r of a query lie in the cells of a 5 x 5 x 5
  // block whose nearest point is within r; fewer kernels are scanned than with 27 cells of r.
  const double radius = sigma_p_ * std::sqrt(2.0 * cutoff_);
  double cell = 0.5 * radius;
  radius_ = radius;
  Eigen::AlignedBox3d box;
  for (const Pose& k : poses_) box.extend(k.p);
  const Vec3 extent = box.sizes();
  // Never more than 64 cells per axis (a few kernels far apart would waste memory otherwise).
  cell = std::max(cell, extent.maxCoeff() / 64.0);
  inv_cell_ = 1.0 / cell;
  grid_origin_ = box.min();
  nx_ = static_cast<int>(extent.x() * inv_cell_) + 1;
  ny_ = static_cast<int>(extent.y() * inv_cell_) + 1;
  nz_ = static_cast<int>(extent.z() * inv_cell_) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
  std::vector<std::uint32_t> cell_of(poses_.size());
  std::vector<std::uint32_t> count(cells + 1, 0);
  for (std::size_t j = 0; j < poses_.size(); ++j) {
    const Vec3 c = (poses_[j].p - grid_origin_) * inv_cell_;
    const int ix = std::min(nx_ - 1, static_cast<int>(c.x())), iy = std::min(ny_ - 1, static_cast<int>(c.y())),
              iz = std::min(nz_ - 1, static_cast<int>(c.z()));
    cell_of[j] = static_cast<std::uint32_t>((static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix);
    ++count[cell_of[j] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cell_begin_ = count;
  const std::size_t n = poses_.size();
  for (auto* v : {&px_, &py_, &pz_, &qw_, &qx_, &qy_, &qz_, &lw_}) v->resize(n);
  std::vector<std::uint32_t> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (std::size_t j = 0; j < n; ++j) {  // counting sort: stable, so the order is deterministic
    const std::uint32_t at = fill[cell_of[j]]++;
    const Pose& k = poses_[j];
    px_[at] = k.p.x();
    py_[at] = k.p.y();
    pz_[at] = k.p.z();
    qw_[at] = k.q.w();
    qx_[at] = k.q.x();
    qy_[at] = k.q.y();
    qz_[at] = k.q.z();
    lw_[at] = log_weights_[j];
  }
}

// log Q(s) over the kernels passing the cut-off d2 = |dp|^2 / (2 sigma^2) + kappa (1 - |q.q'|)
// <= cutoff: all of them (kAll, the reference) or those of the grid cells within the position
// radius of s (the same set: a kernel outside those cells fails the position term alone). Both
// visit the kernels in the same (sorted) order. The terms w_j e^{-d2} are summed directly: the
// weights are normalised (log w_j <= 0) and d2 <= cutoff, so no term overflows and only the
// placeholder weights of Alg. 1's failed samples (1e-300) can underflow. The fast path
// collects the terms' exponents and sums them in blocks with the inline expNonPositive (a few
// ulp from std::exp, which the reference keeps: test_fast_paths bounds the difference).
template <bool kAll>
double QueryDensity::evaluate(const Pose& s) const {
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  const double x = s.p.x(), y = s.p.y(), z = s.p.z();
  const double w = s.q.w(), qx = s.q.x(), qy = s.q.y(), qz = s.q.z();
  constexpr int kBlock = 64;
  double exponents[kBlock];
  int pending = 0;
  double sum = 0.0;
  auto flush = [&] {
    for (int i = 0; i < pending; ++i) sum += kAll ? std::exp(exponents[i]) : expNonPositive(exponents[i]);
    pending = 0;
  };
  auto scan = [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t j = begin; j < end; ++j) {
      const double dx = px_[j] - x, dy = py_[j] - y, dz = pz_[j] - z;
      const double dp = a * (dx * dx + dy * dy + dz * dz);
      if (dp > cutoff_) continue;
      const double dot = std::abs(qw_[j] * w + qx_[j] * qx + qy_[j] * qy + qz_[j] * qz);
      const double d2 = dp + kappa_ * (1.0 - std::min(1.0, dot));
      if (d2 > cutoff_) continue;
      exponents[pending++] = lw_[j] - d2;
      if (pending == kBlock) flush();
    }
  };
  if (kAll) {
    scan(0, static_cast<std::uint32_t>(px_.size()));
  } else {
    const Vec3 c = (s.p - grid_origin_) * inv_cell_;
    const int reach = static_cast<int>(std::ceil(radius_ * inv_cell_));
    const int cx = static_cast<int>(std::floor(c.x())), cy = static_cast<int>(std::floor(c.y())),
              cz = static_cast<int>(std::floor(c.z()));
    const double r2 = radius_ * radius_ * inv_cell_ * inv_cell_;  // in cell units
    // Squared distance (cell units) from the query to the nearest point of cell index i on one axis.
    auto gap = [](double q, int i) {
      const double d = q < i ? i - q : (q > i + 1 ? q - (i + 1) : 0.0);
      return d * d;
    };
    for (int k = std::max(0, cz - reach); k <= std::min(nz_ - 1, cz + reach); ++k) {
      const double gk = gap(c.z(), k);
      if (gk > r2) continue;
      for (int j = std::max(0, cy - reach); j <= std::min(ny_ - 1, cy + reach); ++j) {
        const double gj = gk + gap(c.y(), j);
        if (gj > r2) continue;
        // The cells of one row within reach form one contiguous run of the sorted kernels.
        int i0 = std::max(0, cx - reach), i1 = std::min(nx_ - 1, cx + reach);
        while (i0 <= i1 && gj + gap(c.x(), i0) > r2) ++i0;
        while (i1 >= i0 && gj + gap(c.x(), i1) > r2) --i1;
        if (i0 > i1) continue;
        const std::size_t row = (static_cast<std::size_t>(k) * ny_ + j) * nx_;
        scan(cell_begin_[row + i0], cell_begin_[row + i1 + 1]);
      }
    }
  }
  flush();
  if (!(sum > 0.0)) return floor_log_;
  return std::max(floor_log_, log_norm_ + std::log(sum));
}

double QueryDensity::logDensity(const Pose& s) const { return evaluate<false>(s); }
double QueryDensity::logDensityReference(const Pose& s) const { return evaluate<true>(s); }

Pose QueryDensity::sample(Rng& rng) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), rng.uniform());
  const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), poses_.size() - 1);
  return Pose(sampleGaussian3(rng, poses_[j].p, sigma_p_), sampleVmf(rng, poses_[j].q, kappa_));
}

QueryDensity buildQueryDensity(const ContactModel& model, const FeatureCloud& object, const QueryDensityOptions& o,
                               std::uint64_t seed) {
  o.validate();
  if (object.empty()) throw InputError("query density: the object cloud has no features");
  if (model.kernels().empty()) throw InternalError("query density: contact model has no kernels");
  std::vector<Pose> poses(static_cast<std::size_t>(o.num_kernels));
  std::vector<double> weights(poses.size(), 0.0);
  const std::size_t n = object.size();
  for (std::size_t j = 0; j < poses.size(); ++j) {
    Rng rng(seed, j);
    bool done = false;
    double scale = 1.0;
    for (int widen = 0; widen <= o.max_widenings && !done; ++widen, scale *= 2.0) {
      for (int attempt = 0; attempt < o.max_retries && !done; ++attempt) {
        // (v, r) ~ O(v, r), Eq. 9: a feature uniformly, perturbed by the object kernel.
        const SurfaceFeature& f = object.features[rng.index(n)];
        const Pose v(sampleGaussian3(rng, f.p, o.object_sigma_p), sampleVmf(rng, f.q, o.object_kappa_q));
        const Eigen::Vector2d r(f.r[0] + o.object_sigma_r * rng.normal(), f.r[1] + o.object_sigma_r * rng.normal());
        Pose u;
        if (!model.sampleConditional(r, rng, u, scale)) continue;  // u ~ M_i(u | r)
        poses[j] = v * u;                                           // s = v o u
        weights[j] = std::exp(model.logMarginal(r));                // w = M_i(r)
        done = weights[j] > 0;
      }
    }
    if (!done) {
      // No curvature of this object resembles the contact model's, even widened: the sample
      // stays with a tiny weight so the density remains defined; the type ranks low.
      const SurfaceFeature& f = object.features[rng.index(n)];
      Pose u;
      model.sampleConditional(model.kernels()[0].r, rng, u);
      poses[j] = f.pose() * u;
      weights[j] = 1e-300;
    }
  }
  double sigma_p = model.bandwidth().sigma_p;
  if (o.silverman) {
    // Silverman's rule of thumb in 3-D: sigma = (4 / (d + 2))^(1/(d+4)) n^(-1/(d+4)) * std,
    // with std the mean per-axis weighted standard deviation of the sampled positions.
    double wsum = 0.0;
    Vec3 mean = Vec3::Zero();
    for (std::size_t j = 0; j < poses.size(); ++j) {
      wsum += weights[j];
      mean += weights[j] * poses[j].p;
    }
    mean /= wsum;
    Vec3 var = Vec3::Zero();
    for (std::size_t j = 0; j < poses.size(); ++j) var += weights[j] * (poses[j].p - mean).cwiseAbs2();
    var /= wsum;
    const double sd = (var.cwiseSqrt().sum()) / 3.0;
    const double nn = static_cast<double>(poses.size());
    sigma_p = std::clamp(std::pow(4.0 / 5.0, 1.0 / 7.0) * std::pow(nn, -1.0 / 7.0) * sd, o.sigma_p_min, o.sigma_p_max);
  }
  return QueryDensity(model.link(), std::move(poses), std::move(weights), sigma_p, model.bandwidth().kappa_q, o.cutoff,
                      o.normalised);
}

}  // namespace poegrasp
