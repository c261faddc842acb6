// Surface features (Sec. 3.2): PCA normals per view, principal curvatures from a local quadric,
// the local frame, and the ambiguity sampling of footnote 1.
#include "poegrasp/features/surface_features.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "parallel.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/features/spatial_index.hpp"

namespace poegrasp {

void FeatureOptions::validate() const {
  auto bad = [](const std::string& field, const std::string& what) {
    throw InputError("FeatureOptions." + field + ": " + what);
  };
  if (!(radius > 0 && radius <= 0.2)) bad("radius", "must be in (0, 0.2] m, got " + std::to_string(radius));
  if (min_neighbours < 6) bad("min_neighbours", "must be >= 6 (a quadric has 6 coefficients), got " + std::to_string(min_neighbours));
  if (max_neighbours < min_neighbours) bad("max_neighbours", "must be >= min_neighbours");
  if (!(voxel_size >= 0) || !std::isfinite(voxel_size)) bad("voxel_size", "must be >= 0 m (0 = off)");
  if (!(outlier_radius >= 0) || !std::isfinite(outlier_radius)) bad("outlier_radius", "must be >= 0 m (0 = off)");
  if (outlier_min_neighbours < 1) bad("outlier_min_neighbours", "must be >= 1");
  if (threads < 0) bad("threads", "must be >= 0 (0 = hardware concurrency)");
}

std::string FeatureStats::brief() const {
  std::ostringstream s;
  s << input_points << " points";
  if (after_downsampling != input_points) s << ", " << after_downsampling << " after downsampling";
  if (removed_outliers) s << ", " << removed_outliers << " outliers removed";
  s << ", " << dropped_sparse << " dropped (sparse neighbourhood), " << features << " features";
  return s.str();
}

double ambiguityRotationSigma(double k1, double k2) {
  const double denom = std::max(std::abs(k1), std::abs(k2));
  if (denom < 1e-12) return M_PI;
  const double ratio = (k1 - k2) / denom;
  return M_PI * std::exp(-100.0 * ratio * ratio);
}

namespace {

void requireEnough(const PointCloud& c, int min_neighbours) {
  if (c.empty()) throw InputError("point cloud is empty: no surface features can be computed");
  if (c.size() < static_cast<std::size_t>(min_neighbours))
    throw InputError("point cloud has " + std::to_string(c.size()) + " points, fewer than the " +
                     std::to_string(min_neighbours) + " a neighbourhood needs (min_neighbours)");
}

/// Keeps the points flagged in `keep`, with their normals and views.
void filterCloud(PointCloud& c, const std::vector<char>& keep) {
  PointCloud out;
  out.viewpoints = c.viewpoints;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!keep[i]) continue;
    out.points.push_back(c.points[i]);
    if (!c.normals.empty()) out.normals.push_back(c.normals[i]);
    if (!c.view.empty()) out.view.push_back(c.view[i]);
  }
  c = std::move(out);
}

/// Per-view subsets of point indices (one subset when per_view is off or views are absent).
std::vector<std::vector<int>> viewSubsets(const PointCloud& c, bool per_view) {
  std::map<int, std::vector<int>> m;
  for (std::size_t i = 0; i < c.size(); ++i) m[per_view && !c.view.empty() ? c.view[i] : 0].push_back(static_cast<int>(i));
  std::vector<std::vector<int>> out;
  for (auto& [v, idx] : m) out.push_back(std::move(idx));
  return out;
}

PointCloud voxelDownsample(const PointCloud& c, double voxel) {
  // Centroid per (view, voxel): views stay apart so that per-view normals keep their meaning.
  std::map<std::array<std::int64_t, 4>, std::pair<Vec3, int>> cells;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3& p = c.points[i];
    const std::array<std::int64_t, 4> k{c.view.empty() ? 0 : c.view[i], static_cast<std::int64_t>(std::floor(p.x() / voxel)),
                                        static_cast<std::int64_t>(std::floor(p.y() / voxel)),
                                        static_cast<std::int64_t>(std::floor(p.z() / voxel))};
    auto& cell = cells[k];
    if (cell.second == 0) cell.first = Vec3::Zero();
    cell.first += p;
    ++cell.second;
  }
  PointCloud out;
  out.viewpoints = c.viewpoints;
  for (const auto& [k, cell] : cells) {
    out.points.push_back(cell.first / cell.second);
    if (!c.view.empty()) out.view.push_back(static_cast<int>(k[0]));
  }
  return out;
}

}  // namespace

std::size_t estimateNormals(PointCloud& cloud, double radius, int min_neighbours, bool per_view, int threads) {
  requireEnough(cloud, min_neighbours);
  const std::size_t n = cloud.size();
  cloud.normals.assign(n, Vec3::Zero());
  std::vector<char> keep(n, 0);
  for (const auto& subset : viewSubsets(cloud, per_view)) {
    const RadiusIndex index(cloud.points, subset, 0.5 * radius);
    detail::parallelChunks(subset.size(), threads, [&](std::size_t b, std::size_t e) {
      std::vector<int> nb;
      for (std::size_t s = b; s < e; ++s) {
        const auto i = static_cast<std::size_t>(subset[s]);
        index.radiusSearch(cloud.points[i], radius, nb);
        if (nb.size() < static_cast<std::size_t>(min_neighbours)) continue;
        Vec3 mean = Vec3::Zero();
        for (int j : nb) mean += cloud.points[static_cast<std::size_t>(j)];
        mean /= static_cast<double>(nb.size());
        Mat3 cov = Mat3::Zero();
        for (int j : nb) {
          const Vec3 d = cloud.points[static_cast<std::size_t>(j)] - mean;
          cov.noalias() += d * d.transpose();
        }
        Eigen::SelfAdjointEigenSolver<Mat3> es;
        es.computeDirect(cov);
        Vec3 nn = es.eigenvectors().col(0);  // smallest spread: the normal (Kanatani-style PCA)
        if (!nn.allFinite() || nn.norm() < 0.5) continue;
        nn.normalize();
        if (nn.dot(cloud.viewpointOf(i) - cloud.points[i]) < 0) nn = -nn;
        cloud.normals[i] = nn;
        keep[i] = 1;
      }
    });
  }
  std::size_t dropped = 0;
  for (char k : keep) dropped += !k;
  if (dropped == n)
    throw InputError("point cloud: no point has " + std::to_string(min_neighbours) + " neighbours within " +
                     std::to_string(radius) + " m (too sparse for surface normals)");
  if (dropped) filterCloud(cloud, keep);
  return dropped;
}

FeatureCloud computeFeatures(const PointCloud& input, const FeatureOptions& o, std::uint64_t seed, FeatureStats* stats) {
  o.validate();
  requireEnough(input, o.min_neighbours);
  if (!input.view.empty() && input.view.size() != input.size())
    throw InputError("point cloud: view has " + std::to_string(input.view.size()) + " entries for " +
                     std::to_string(input.size()) + " points");
  FeatureStats st;
  st.input_points = input.size();
  PointCloud c;
  c.viewpoints = input.viewpoints;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (!input.points[i].allFinite()) continue;  // loaders skip these already; in-memory clouds may not
    c.points.push_back(input.points[i]);
    if (!input.view.empty()) c.view.push_back(input.view[i]);
  }
  if (!c.view.empty())
    for (int v : c.view)
      if (v < 0 || static_cast<std::size_t>(v) >= c.viewpoints.size())
        throw InputError("point cloud: view index " + std::to_string(v) + " but only " + std::to_string(c.viewpoints.size()) +
                         " viewpoints");
  if (o.voxel_size > 0) c = voxelDownsample(c, o.voxel_size);
  st.after_downsampling = c.size();
  if (o.outlier_radius > 0) {
    const RadiusIndex index(c.points, o.outlier_radius);
    std::vector<char> keep(c.size(), 0);
    detail::parallelChunks(c.size(), o.threads, [&](std::size_t b, std::size_t e) {
      std::vector<int> nb;
      for (std::size_t i = b; i < e; ++i) {
        index.radiusSearch(c.points[i], o.outlier_radius, nb);
        keep[i] = nb.size() > static_cast<std::size_t>(o.outlier_min_neighbours);  // itself included
      }
    });
    const std::size_t before = c.size();
    filterCloud(c, keep);
    st.removed_outliers = before - c.size();
  }
  requireEnough(c, o.min_neighbours);
  st.dropped_sparse = estimateNormals(c, o.radius, o.min_neighbours, o.per_view_normals, o.threads);

  // Curvatures on the merged cloud (all views: denser, and the poses are exact).
  const std::size_t n = c.size();
  // Dense merged clouds (7 views) hold far more neighbours than the fit needs: the index then
  // holds every k-th point only (k from the mean neighbourhood of 64 evenly spaced probes), which
  // thins each neighbourhood evenly and makes the search k times cheaper.
  std::size_t thin = 1;
  {
    const RadiusIndex probe_index(c.points, 0.5 * o.radius);
    std::vector<int> nb;
    std::size_t total = 0, probes = 0;
    for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 64), ++probes) {
      probe_index.radiusSearch(c.points[i], o.radius, nb);
      total += nb.size();
    }
    const double mean = probes ? static_cast<double>(total) / static_cast<double>(probes) : 0.0;
    if (mean > 1.5 * o.max_neighbours) thin = static_cast<std::size_t>(mean / o.max_neighbours);
  }
  std::vector<int> subset;
  for (std::size_t i = 0; i < n; i += thin) subset.push_back(static_cast<int>(i));
  const RadiusIndex index(c.points, subset, 0.5 * o.radius);
  const int min_fit = thin > 1 ? 6 : o.min_neighbours;  // the sparse-point test was made on the full cloud
  std::vector<SurfaceFeature> feats(n);
  std::vector<char> ok(n, 0);
  detail::parallelChunks(n, o.threads, [&](std::size_t b, std::size_t e) {
    std::vector<int> nb;
    for (std::size_t i = b; i < e; ++i) {
      index.radiusSearch(c.points[i], o.radius, nb);
      if (nb.size() < static_cast<std::size_t>(min_fit)) continue;
      const Vec3& p = c.points[i];
      const Vec3 nz = c.normals[i];
      const Vec3 t1 = nz.unitOrthogonal(), t2 = nz.cross(t1);
      // Least squares h = A u^2 + B uv + C v^2 + D u + E v + F with u, v scaled by 1/radius
      // (conditioning); thinned evenly to at most max_neighbours points.
      const std::size_t m = nb.size();
      const std::size_t step = m > static_cast<std::size_t>(o.max_neighbours) ? (m + o.max_neighbours - 1) / o.max_neighbours : 1;
      Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
      const double inv_r = 1.0 / o.radius;
      for (std::size_t k = 0; k < m; k += step) {
        const Vec3 d = c.points[static_cast<std::size_t>(nb[k])] - p;
        const double u = d.dot(t1) * inv_r, v = d.dot(t2) * inv_r, h = d.dot(nz);
        const double row[6] = {u * u, u * v, v * v, u, v, 1.0};
        for (int r = 0; r < 6; ++r) {
          for (int q = 0; q <= r; ++q) ata(r, q) += row[r] * row[q];
          atb[r] += h * row[r];
        }
      }
      for (int r = 0; r < 6; ++r)
        for (int q = r + 1; q < 6; ++q) ata(r, q) = ata(q, r);
      const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata);
      if (ldlt.info() != Eigen::Success) continue;
      const Eigen::Matrix<double, 6, 1> coef = ldlt.solve(atb);
      if (!coef.allFinite()) continue;
      const double r2 = o.radius * o.radius;
      const double fxx = 2 * coef[0] / r2, fxy = coef[1] / r2, fyy = 2 * coef[2] / r2;
      const double fx = coef[3] * inv_r, fy = coef[4] * inv_r;
      // Shape operator S = I^-1 II of the graph z = f(x, y) at the origin: the generalised
      // eigenproblem II w = lambda I w. The normal points to +h, the surface's outside, so a
      // surface bending away from it (a sphere: f = -(x^2 + y^2) / 2R) has lambda = -1/R; the
      // curvature of the documented convention is k = -lambda.
      const double wn = std::sqrt(1 + fx * fx + fy * fy);
      Eigen::Matrix2d I, II;
      I << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
      II << fxx / wn, fxy / wn, fxy / wn, fyy / wn;
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> ges(II, I);
      if (ges.info() != Eigen::Success) continue;
      const double k1 = -ges.eigenvalues()[0], k2 = -ges.eigenvalues()[1];  // ascending lambda: k1 >= k2
      const Eigen::Vector2d w = ges.eigenvectors().col(0);
      const Vec3 pd = w[0] * t1 + w[1] * t2 + (fx * w[0] + fy * w[1]) * nz;
      Mat3 frame = frameFromZX(nz, pd);
      if (o.ambiguity_sampling) {
        // Footnote 1: pd and -pd are equally valid (50/50), and near-umbilic points get a rotation
        // about the normal of std dev pi exp(-100 ((k1 - k2) / k1)^2). Stream i: thread-independent.
        Rng rng(seed, i);
        const bool flip = rng.uniform() < 0.5;
        const double angle = (flip ? M_PI : 0.0) + ambiguityRotationSigma(k1, k2) * rng.normal();
        frame = frame * Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
      }
      SurfaceFeature& f = feats[i];
      f.p = p;
      f.q = Quat(frame).normalized();
      f.r = Eigen::Vector2d(k1, k2);
      ok[i] = 1;
    }
  });
  FeatureCloud out;
  out.viewpoints = c.viewpoints;
  for (std::size_t i = 0; i < n; ++i)
    if (ok[i]) out.features.push_back(feats[i]);
  st.dropped_sparse += n - out.size();
  st.features = out.size();
  if (out.empty()) throw InputError("point cloud: no point has a neighbourhood large enough for curvature");
  if (stats) *stats = st;
  return out;
}

double surfaceCoverage(const TriangleMesh& mesh, const PointCloud& cloud, double tolerance, std::size_t samples,
                       std::uint64_t seed) {
  if (cloud.empty() || mesh.empty()) return 0.0;
  Rng rng(seed, 0);
  const std::vector<Vec3> s = sampleSurface(mesh, samples, rng);
  const RadiusIndex index(cloud.points, tolerance);
  std::size_t hit = 0;
  for (const auto& q : s) hit += index.nearestWithin(q, tolerance) >= 0;
  return s.empty() ? 0.0 : static_cast<double>(hit) / static_cast<double>(s.size());
}

}  // namespace poegrasp
