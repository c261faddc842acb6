// Surface features of Sec. 3.2: for each point a frame (z = outward normal, x = first principal
// direction, y = z cross x) and the principal curvatures r = (k1, k2), k1 >= k2, in 1/m.
//
// Curvature sign: positive where the surface bends away from its normal, i.e. convex seen from
// outside along the outward (viewpoint-facing) normal: a sphere of radius R gives k1 = k2 = +1/R,
// a cylinder (1/R, 0), a plane (0, 0), the inside of a bowl negative values.
// Curvature is true curvature (1/m): the eigenvalues of the shape operator of a quadric
// z = a x^2 + b xy + c y^2 + d x + e y + f fitted in the tangent frame (reference-parameters.md:
// the original's PCL measure is not in 1/m).
#pragma once
#include <cstdint>
#include <string>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp {

struct FeatureOptions {
  double radius = 0.015;            ///< m, (0, 0.2]: PCA normal and quadric neighbourhood
  int min_neighbours = 10;          ///< [6, inf): fewer (the point included) and the point is dropped
  int max_neighbours = 256;         ///< [min_neighbours, inf): larger neighbourhoods are thinned evenly
  double voxel_size = 0.0;          ///< m, [0, inf): voxel-grid downsampling (per view), 0 = off; paper 0.0015
  double outlier_radius = 0.0;      ///< m, [0, inf): radius outlier removal, 0 = off
  int outlier_min_neighbours = 5;   ///< [1, inf): neighbours needed within outlier_radius to stay
  bool per_view_normals = true;     ///< PCA over points of the same view only (reference-parameters.md)
  bool ambiguity_sampling = true;   ///< Sec. 3.2, footnote 1: random pd sign and rotation about the normal
  int threads = 0;                  ///< [0, inf): 0 = hardware concurrency; results do not depend on it
  /// Throws InputError naming the bad field.
  void validate() const;
};

struct FeatureStats {
  std::size_t input_points = 0;
  std::size_t after_downsampling = 0;
  std::size_t removed_outliers = 0;
  std::size_t dropped_sparse = 0;  ///< points whose neighbourhood was too small
  std::size_t features = 0;
  std::string brief() const;
};

/// Normals by PCA over the neighbours within `radius` (of the same view when `per_view`),
/// oriented towards each point's viewpoint. Points with fewer than `min_neighbours` neighbours
/// are removed; returns how many. InputError if the cloud has fewer than min_neighbours points.
std::size_t estimateNormals(PointCloud& cloud, double radius, int min_neighbours, bool per_view = true, int threads = 0);

/// The features of a cloud (Sec. 3.2). Per point i the ambiguity sampling draws from Rng(seed, i)
/// (i indexes the points after downsampling and outlier removal), so the result is the same for
/// any thread count. InputError for an empty cloud or one with fewer points than a neighbourhood
/// needs.
FeatureCloud computeFeatures(const PointCloud& cloud, const FeatureOptions& options, std::uint64_t seed,
                             FeatureStats* stats = nullptr);

/// Standard deviation of the random rotation about the normal (footnote 1 of Sec. 3.2, values
/// of the original): pi * exp(-100 ((k1 - k2) / k1)^2), with |k1| (and |k2| when larger) in the
/// denominator so that concave points are treated like convex ones; pi when k1 = k2 = 0.
double ambiguityRotationSigma(double k1, double k2);

/// Fraction of the surface of `mesh_world` (area-weighted samples) within `tolerance` m of a
/// point of `cloud`: how much of the object a scan has seen.
double surfaceCoverage(const TriangleMesh& mesh_world, const PointCloud& cloud, double tolerance = 0.003,
                       std::size_t samples = 20000, std::uint64_t seed = 1);

}  // namespace poegrasp
