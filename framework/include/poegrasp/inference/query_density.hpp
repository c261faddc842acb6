// The query density of Sec. 4.1: where link L_i can be placed on a new object, built by Alg. 1
// from the link's contact model M_i and the object's features, and represented by K_Q weighted
// pose kernels (Eq. 21). Evaluated in the hot loop of Eq. 23, so it has a fast path (a tree that
// bounds position and orientation together, with a cut-off and an optional cap on the number of
// kernels, Sec. 4.2 / 8.1's nearest-neighbour search) and a brute-force reference with the same
// cut-off and cap semantics.
#pragma once
#include <cstdint>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/learning/contact_model.hpp"
#include "poegrasp/math/kernels.hpp"

namespace poegrasp {

struct QueryDensityOptions {
  int num_kernels = 5000;  ///< K_Q (Table 1: 5000 for 1 view, 2000 for 7 views), [1, 1000000]
  /// Kernel bandwidth: Silverman's rule of thumb on the sampled positions (Sec. 4.1, the paper),
  /// or the contact model's own sigma_p (the original).
  bool silverman = true;
  double sigma_p_min = 0.002;  ///< m, floor of the Silverman bandwidth
  double sigma_p_max = 0.02;   ///< m, ceiling of the Silverman bandwidth
  /// Kernels whose log value is more than this below their peak are ignored, in the fast path and
  /// the reference alike (the original cuts at e^-25: 5 sigma_p and 1 - |q.q'| > 25 / kappa).
  /// The default, 12, drops terms below e^-12 = 6e-6 of their peak; it shrinks the searched
  /// position radius from 7.1 to 4.9 sigma_p and the orientation cone from 58 to 40 degrees
  /// (docs/performance.md).
  double cutoff = 12.0;
  /// Evaluate Q_i as a normalised density (Eq. 21 with N_3 and C_4), or with kernels of peak 1
  /// like the original code (default). In metres a normalised 5 mm kernel peaks near e^13, so
  /// log Q > 0 and Eq. 26's exponent N_max / N_g would then favour the types with fewer links;
  /// with peak-1 kernels log Q <= 0 and, as Sec. 6 says, the likelihood falls as links are added,
  /// which is what Eq. 26 corrects. Only cross-type comparisons change: within a type the two
  /// differ by a constant.
  bool normalised = false;
  int max_retries = 100;        ///< re-draws of (v, r) when r matches no model feature
  int max_widenings = 10;       ///< then the curvature bandwidth is doubled, up to this many times
  /// Bandwidth of the object model O(v, r) (Eq. 9) used for sampling test features.
  double object_sigma_p = 0.002;   ///< m
  double object_kappa_q = 400.0;
  double object_sigma_r = 2.0;     ///< 1/m
  void validate() const;
};

class QueryDensity {
 public:
  QueryDensity() = default;
  /// Kernels with raw weights (Alg. 1's w_ij = M_i(r)); normalised here, the raw sum kept.
  QueryDensity(int link, std::vector<Pose> kernels, std::vector<double> raw_weights, double sigma_p, double kappa,
               double cutoff, bool normalised = false);

  int link() const { return link_; }
  std::size_t size() const { return poses_.size(); }
  const std::vector<Pose>& kernels() const { return poses_; }
  const std::vector<double>& weights() const { return weights_; }
  double rawWeightSum() const { return raw_weight_sum_; }
  double sigmaP() const { return sigma_p_; }
  double kappa() const { return kappa_; }

  /// Largest neighbour cap logDensity accepts (its scratch lives on the stack).
  static constexpr int kMaxNeighbours = 1000;
  /// log Q_i(s), Eq. 21 (normalised, or with peak-1 kernels: QueryDensityOptions::normalised),
  /// over the kernels within the cut-off. Never -inf: a pose farther than the cut-off from every
  /// kernel gets floorLog(). With max_neighbours = k > 0 only the k kernels nearest to s
  /// (smallest kernel distance d2, ties to the lower kernels() index) among those within
  /// the cut-off are summed: the paper's suggestion (Sec. 4.2, 8.1) and the original code's k-d
  /// radius search with at most k results. k in [0, kMaxNeighbours]; 0: no cap.
  double logDensity(const Pose& s, int max_neighbours = 0) const;
  /// An approximate logDensity(s, max_neighbours) with bounded work: the tree's leaves are
  /// visited nearest bound first (FLANN's priority search) and the search stops after max_leaves
  /// leaves, so its cost grows with the tree's depth, log K_Q, instead of with the number of
  /// leaves whose bounds reach the cut-off. The value sums the kernels found (within the cut-off,
  /// the k nearest of them with a cap), so it never exceeds the uncapped logDensity(s). Where the
  /// search ends before the budget, every leaf left is provably beyond the threshold and the value
  /// is logDensity(s, max_neighbours) up to rounding; *exact (if given) says whether it did.
  /// max_leaves >= 1.
  double logDensityBounded(const Pose& s, int max_neighbours, int max_leaves, bool* exact = nullptr) const;
  /// The same quantity by brute force over every kernel (the reference of the fast path), with the
  /// same cap rule.
  double logDensityReference(const Pose& s, int max_neighbours = 0) const;
  /// A superset of the kernels within the cut-off of every pose near an anchor pose, kept by a
  /// caller between evaluations at poses that move little (an annealing candidate's proposals:
  /// Verlet's neighbour lists in molecular dynamics). logDensityIn() over it is logDensity()
  /// without the tree walk. "Near" is in the kernel distance itself: d2 = a |dp|^2 + kappa (1 -
  /// |q.q'|) is the square of a metric (a |dp|^2 plus kappa / 2 times the squared chordal distance
  /// of the quaternions, sign-aligned), so a pose within sqrt(d2) <= R of the anchor has every
  /// kernel within the cut-off C among those within (sqrt(C) + R)^2 of the anchor. Plain data;
  /// it belongs to the density that made it.
  struct Neighbourhood {
    double anchor[7] = {0, 0, 0, 1, 0, 0, 0};  ///< position (m), then the quaternion (w, x, y, z)
    double radius2 = -1.0;  ///< R^2: poses with d2 <= R^2 from the anchor are covered; < 0: none
    std::vector<std::uint32_t> kernels;  ///< positions in the tree's order, ascending
  };
  /// Makes `hood` the list around `anchor` for poses up to `reach` metres and `turn` radians of
  /// rotation away (R^2 = a reach^2 + kappa (1 - cos(turn / 2)): a pose may trade one for the
  /// other), reusing its storage; reach >= 0, turn in [0, pi]. Returns logDensity(anchor), bit
  /// for bit: the list is made in the same walk as the value.
  double neighbourhood(const Pose& anchor, double reach, double turn, Neighbourhood& hood) const;
  /// True if `pose` is within hood's radius of its anchor (and hood was made by this density).
  bool covers(const Neighbourhood& hood, const Pose& pose) const;
  /// logDensity(pose) (no cap), bit for bit, over the kernels of a hood that covers(pose): the
  /// same terms, added in the same order (the uncapped search visits the tree left to right).
  double logDensityIn(const Neighbourhood& hood, const Pose& pose) const;

  /// log Q_i(s) as logDensity(s, max_neighbours) gives it, up to rounding, and its gradient
  /// (for gradient-based refinement): d_p = d log Q / dp, d_w = d log Q / dw for the rotation
  /// R' = exp([w]x) R(s) (world frame). Over the same kernels as the value: those within the
  /// cut-off (the max_neighbours nearest of them with a cap), so the gradient is exact wherever
  /// no kernel sits on the cut-off; at the floor it is zero. Where `hood` (may be null) covers s
  /// and there is no cap, only its kernels are visited; otherwise every kernel is.
  double logDensityGradient(const Pose& s, int max_neighbours, const Neighbourhood* hood, Vec3& d_p, Vec3& d_w) const;

  /// The value of a kernel of average weight exactly at the cut-off: the finite floor.
  double floorLog() const { return floor_log_; }
  /// An upper bound of logDensity() and logDensityReference() at any pose: the weights sum to 1
  /// and every kernel peaks at e^{log_norm}, so log Q <= log_norm; 1e-9 covers the rounding of
  /// the weights' sum (K_Q ulps) and of the exponentials.
  double maxLog() const { return log_norm_ + 1e-9; }
  /// A pose drawn from Q_i (kernel by weight, then perturbed by the kernel).
  Pose sample(Rng& rng) const;

 private:
  int link_ = -1;
  std::vector<Pose> poses_;
  std::vector<double> weights_, log_weights_, cumulative_;
  double raw_weight_sum_ = 0.0;
  double sigma_p_ = 0.005, kappa_ = 200.0, cutoff_ = 25.0;
  double log_norm_ = 0.0;  // log N_3 normaliser + log C_4 + kappa - log 2
  double floor_log_ = 0.0;
  // The fast path's kernels in the tree's leaf order (each node's kernels are one contiguous run):
  // per leaf, blocks of P = 2 a (p - origin_), Q = kappa q and c = a |p - origin_|^2 + kappa
  // (leafDistances() in the .cpp); their log weights; order_[j], the kernels() index of tree
  // position j.
  std::vector<double> block_, lw_;
  // The same eight figures per kernel, kernel-major (one cache line each) in tree order: what
  // logDensityIn reads for a scattered list of kernels.
  std::vector<double> rows_;
  std::vector<std::uint32_t> order_;
  Vec3 origin_ = Vec3::Zero();
  /// A node of the kernel tree: the bounding box of its kernels' positions and a cone of radius
  /// rho around an axis c (a quaternion of norm >= 1) holding their orientations, which together
  /// bound the kernel distance of any of its kernels from below.
  struct alignas(64) Node {  // one cache line; single precision, rounded outwards (buildTree)
    float lo[3], hi[3];
    float c[4];
    float cos_rho, sin_rho;
    std::uint32_t begin, end;
    std::int32_t left = -1;  // children left and left + 1, or none (a leaf)
  };
  std::vector<Node> nodes_;  // nodes_[0] is the root
  void buildTree();
  // A lower bound of the kernel distance d2 over the kernels of node n.
  double lowerBound(const Node& n, const double* s, double a) const;
  double finish(double sum) const;
  struct StackEntry {
    std::int32_t node;
    double bound;
  };
  void leafDistances(const Node& n, const double* r, double ax2, double* d2) const;
  void pushChildren(const Node& n, const double* s, double a, double limit, StackEntry* stack, int& top) const;
  // Depth first, left to right, over the nodes whose bound is within limit; leaf(n) for each leaf
  // reached, so leaves come in tree order (the order of the uncapped sums). Defined in the .cpp.
  template <class Leaf>
  void walkInOrder(const double* s, double a, double limit, Leaf&& leaf) const;
};

/// Alg. 1: K_Q samples (v, r) ~ O, u ~ M_i(u | r), weight M_i(r), s = v o u. Deterministic for a
/// seed: sample j draws from Rng(seed, j).
QueryDensity buildQueryDensity(const ContactModel& model, const FeatureCloud& object, const QueryDensityOptions& options,
                               std::uint64_t seed);

}  // namespace poegrasp
