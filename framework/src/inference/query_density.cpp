#include "poegrasp/inference/query_density.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/simd.hpp"
#include "poegrasp/math/fast_exp.hpp"

#ifdef POEGRASP_X86_DISPATCH
#include <immintrin.h>
#endif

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
  buildTree();
}

namespace {
// Kernels per leaf of the tree: small enough that a leaf's bound prunes, large enough that the
// per-node bound (a box distance, a 4-D dot product and a square root) is paid once per several
// kernels. 64 since the distance loop runs 8 lanes wide (core/simd.hpp): on the mug's real query
// densities (queryDensityReal in bench/micro) 16, 32, 64, 128 and 256 took 8.7, 6.6, 5.9, 5.8
// and 6.0 us per evaluation (docs/performance.md, "Update 5").
constexpr std::uint32_t kLeafSize = 64;
// Nodes are pruned only when their bound exceeds the threshold by this much (in units of d2):
// the bound and the kernel distance are rounded differently, and a kernel at the threshold must
// never be lost to rounding (it would change a value by ~e^-12 relative). The cone radius gets
// its own margin below.
constexpr double kSlack = 1e-9;
constexpr int kStackSize = 128;  // > tree depth + 1 (median splits: depth <= 18 for 1e6 kernels)
using Vec4 = Eigen::Vector4d;
inline double square(double x) { return x * x; }
Vec4 wxyz(const Quat& q) { return Vec4(q.w(), q.x(), q.y(), q.z()); }

// A split key rounded to single precision (any split is a valid one, and 1e-8 m or 1e-7 in a
// quaternion's dot product is far below the kernels' spacing) packed above the kernel's index:
// one integer that orders by key, then index, a strict total order (the set of the k smallest is
// unique) compared in one instruction.
using Keyed = std::uint64_t;
inline Keyed packKey(double key, std::uint32_t j) {
  const float f = static_cast<float>(key);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  bits = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);  // IEEE order as unsigned order
  return (static_cast<std::uint64_t>(bits) << 32) | j;
}
inline bool keyedLess(Keyed x, Keyed y) { return x < y; }

// Puts the k smallest of a[0, n) first (in some order) and the k-th smallest at a[k]: quickselect
// with a branch-free Lomuto partition (every element is swapped; the boundary advances by the
// comparison's result). std::nth_element's branch on each comparison is mispredicted about half
// the time on these keys; it was most of buildTree's time (docs/performance.md, Update 13).
void selectKth(Keyed* a, std::size_t n, std::size_t k) {
  std::size_t lo = 0, hi = n;
  while (hi - lo > 16) {
    std::size_t m = lo + (hi - lo) / 2;
    if (hi - lo > 256) {
      // The pivot from a sample of 15, the one at k's relative rank in it, so that the
      // partition ends near k and the next range is a fraction of this one (Floyd and Rivest's
      // idea).
      std::size_t pos[15];
      for (int t = 0; t < 15; ++t) pos[t] = lo + (hi - lo) * static_cast<std::size_t>(2 * t + 1) / 30;
      for (int t = 1; t < 15; ++t)
        for (int u = t; u > 0 && keyedLess(a[pos[u]], a[pos[u - 1]]); --u) std::swap(pos[u], pos[u - 1]);
      m = pos[std::min<std::size_t>(14, (k - lo) * 15 / (hi - lo))];
    } else {  // the median of three
      if (keyedLess(a[m], a[lo])) std::swap(a[m], a[lo]);
      if (keyedLess(a[hi - 1], a[m])) {
        std::swap(a[hi - 1], a[m]);
        if (keyedLess(a[m], a[lo])) std::swap(a[m], a[lo]);
      }
    }
    std::swap(a[m], a[hi - 1]);  // the pivot at the end
    const Keyed pivot = a[hi - 1];
    std::size_t store = lo;
    for (std::size_t i = lo; i + 1 < hi; ++i) {
      const Keyed x = a[i];
      a[i] = a[store];
      a[store] = x;
      store += keyedLess(x, pivot) ? 1 : 0;
    }
    std::swap(a[store], a[hi - 1]);
    if (k < store) hi = store;
    else if (k > store) lo = store + 1;
    else return;
  }
  for (std::size_t i = lo + 1; i < hi; ++i)  // insertion sort of the last few
    for (std::size_t t = i; t > lo && keyedLess(a[t], a[t - 1]); --t) std::swap(a[t], a[t - 1]);
}
}  // namespace

// For a kernel of node n: |dp| >= the distance from s to the box, and, with theta the angle from
// s to the cone axis c (cos theta = |c.s|) and rho the cone's radius, the angle from s to the
// kernel's orientation is >= theta - rho, so |q.s| <= cos(theta - rho) = |c.s| cos rho +
// sqrt(1 - |c.s|^2) sin rho when theta > rho, and <= 1 otherwise.
inline double QueryDensity::lowerBound(const Node& n, const double* s, double a) const {
  double g2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double g = std::max({0.0, double(n.lo[d]) - s[d], s[d] - double(n.hi[d])});
    g2 += g * g;
  }
  const double t = std::min(1.0, std::abs(double(n.c[0]) * s[3] + double(n.c[1]) * s[4] + double(n.c[2]) * s[5] +
                                          double(n.c[3]) * s[6]));
  const double cr = n.cos_rho, sr = n.sin_rho;
  const double u = t >= cr ? 1.0 : t * cr + std::sqrt(1.0 - t * t) * sr;
  return a * g2 + kappa_ * (1.0 - std::min(1.0, u));
}

// A median-split tree over the kernels (Sec. 8.1's nearest-neighbour search over kernels). The
// position grid it replaces bounded position only, and the orientation term then rejected 89 % of
// the kernels it returned (docs/performance.md); here every node also bounds orientation, by a
// cone around a mean quaternion. Deterministic: nth_element with ties broken by kernel index.
void QueryDensity::buildTree() {
  const std::size_t n = poses_.size();
  const double sa = 1.0 / (std::sqrt(2.0) * sigma_p_);
  std::vector<std::uint32_t> idx(n);
  for (std::size_t j = 0; j < n; ++j) idx[j] = static_cast<std::uint32_t>(j);
  std::vector<Vec4> quats(n);
  for (std::size_t j = 0; j < n; ++j) quats[j] = wxyz(poses_[j].q);
  std::vector<Keyed> keyed;  // (split key, kernel) of the node being split
  nodes_.clear();
  nodes_.reserve(4 * (n / kLeafSize + 1));
  Node root;
  root.begin = 0;
  root.end = static_cast<std::uint32_t>(n);
  nodes_.push_back(root);
  std::vector<std::size_t> pending{0};
  std::vector<Vec4, Eigen::aligned_allocator<Vec4>> parent_axis(1, Vec4::Zero());  // per node: its parent's mean
  while (!pending.empty()) {
    const std::size_t id = pending.back();
    pending.pop_back();
    Node nd = nodes_[id];
    const std::uint32_t b = nd.begin, e = nd.end;
    Eigen::AlignedBox3d box;
    for (std::uint32_t k = b; k < e; ++k) box.extend(poses_[idx[k]].p);
    // Nodes are stored in single precision (64 bytes, one cache line: the bounds are most of the
    // search's cost), every figure rounded outwards so the bound stays a lower bound.
    for (int d = 0; d < 3; ++d) {
      nd.lo[d] = std::nextafter(static_cast<float>(box.min()[d]), -INFINITY);
      nd.hi[d] = std::nextafter(static_cast<float>(box.max()[d]), INFINITY);
    }
    // Cone axis: the mean of the orientations, each with its sign aligned to the current axis
    // (at the root two passes from the first kernel's; below, one from the parent's mean, which
    // already aligns the signs of every kernel of its cone); any axis gives a valid bound, a
    // central one a tight one.
    Vec4 c = id == 0 ? quats[idx[b]] : parent_axis[id];
    for (int pass = 0, passes = id == 0 ? 2 : 1; pass < passes; ++pass) {
      Vec4 m = Vec4::Zero();
      for (std::uint32_t k = b; k < e; ++k) {
        // A sign, not a select of q or -q: no branch to mispredict (the signs are random);
        // times +-1 is exact.
        const Vec4& q = quats[idx[k]];
        m += std::copysign(1.0, c.dot(q)) * q;
      }
      if (m.norm() > 1e-12) c = m.normalized();
    }
    // The stored axis is c in single precision scaled to a norm >= 1, so that |c.s| over-estimates
    // the cosine to the unit axis (a conservative bound); the radius is measured from that axis.
    Eigen::Vector4f cf = (c * (1.0 + 4e-7)).cast<float>();
    while (cf.cast<double>().norm() < 1.0) cf *= 1.0f + 1e-7f;
    const Vec4 axis = cf.cast<double>().normalized();
    double min_dot = 1.0;
    for (std::uint32_t k = b; k < e; ++k) min_dot = std::min(min_dot, std::abs(axis.dot(quats[idx[k]])));
    // 1e-6 rad of margin: acos is ill-conditioned near 1 (an error of 1e-16 in the dot product
    // moves the angle by ~1e-8) and cos, sin are stored to 6e-8; a cone too narrow by rounding
    // could drop a kernel.
    const double rho = std::acos(std::min(1.0, min_dot)) + 1e-6;
    for (int d = 0; d < 4; ++d) nd.c[d] = cf[d];
    nd.cos_rho = rho >= 0.5 * M_PI ? 0.0f : static_cast<float>(std::cos(rho));
    nd.sin_rho = rho >= 0.5 * M_PI ? 1.0f : static_cast<float>(std::sin(rho));
    if (e - b > kLeafSize) {
      // Split on position (the box's longest side) or orientation, whichever spreads more in
      // units of the kernel distance: sqrt(a) times the half side, against sqrt(kappa (1 - cos
      // rho)) for the cone. An orientation split is a ball-tree split: two far-apart orientations
      // A (the farthest from the axis) and B (the farthest from A), each kernel keyed by
      // |q.B| - |q.A|, so that both halves get narrower cones (halving the range of one
      // quaternion component leaves them nearly as wide).
      int dim = 0;
      const Vec3 side = box.sizes();
      for (int d = 1; d < 3; ++d)
        if (side[d] > side[dim]) dim = d;
      const double pos_spread = 0.5 * sa * side[dim];
      const double rot_spread = std::sqrt(kappa_ * (1.0 - std::min(1.0, min_dot)));
      Vec4 qa = c, qb = c;
      if (rot_spread > pos_spread) {
        dim = 3;
        auto farthest = [&](const Vec4& from) {
          double lo = 2.0;
          Vec4 out = from;
          for (std::uint32_t k = b; k < e; ++k) {
            const double t = std::abs(from.dot(quats[idx[k]]));
            if (t < lo) lo = t, out = quats[idx[k]];
          }
          return out;
        };
        qa = farthest(c);
        qb = farthest(qa);
      }
      // Each kernel's key computed once (not twice per comparison) and selected beside its index.
      keyed.resize(e - b);
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t j = idx[k];
        keyed[k - b] = packKey(dim < 3 ? poses_[j].p[dim] : std::abs(quats[j].dot(qb)) - std::abs(quats[j].dot(qa)), j);
      }
      const std::uint32_t mid = b + (e - b) / 2;
      selectKth(keyed.data(), e - b, mid - b);
      for (std::uint32_t k = b; k < e; ++k) idx[k] = static_cast<std::uint32_t>(keyed[k - b]);
      Node l, r;
      l.begin = b;
      l.end = mid;
      r.begin = mid;
      r.end = e;
      nd.left = static_cast<std::int32_t>(nodes_.size());
      nodes_.push_back(l);
      nodes_.push_back(r);
      parent_axis.resize(nodes_.size());
      parent_axis[static_cast<std::size_t>(nd.left)] = parent_axis[static_cast<std::size_t>(nd.left) + 1] = c;
      pending.push_back(static_cast<std::size_t>(nd.left) + 1);
      pending.push_back(static_cast<std::size_t>(nd.left));
    }
    nodes_[id] = nd;
  }
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  origin_ = Vec3(0.5 * (double(nodes_[0].lo[0]) + nodes_[0].hi[0]), 0.5 * (double(nodes_[0].lo[1]) + nodes_[0].hi[1]),
                 0.5 * (double(nodes_[0].lo[2]) + nodes_[0].hi[2]));
  // Rows (rows_): each kernel's eight figures P = 2 a (p - origin_), Q = kappa q and c, in tree
  // order. Leaf-blocked structure of arrays (block_): leaf [b, e) holds its m = e - b kernels'
  // P_x, P_y, P_z, Q_w, Q_x, Q_y, Q_z and c as eight runs of m doubles at block_[8 b]: one
  // contiguous stretch per leaf (prefetched as one stream) that the distance loop reads with unit
  // stride. Both are appended in order, not zero-filled and then overwritten (two 8 n arrays a
  // density, written once).
  order_ = idx;
  lw_.clear();
  lw_.reserve(n);
  for (std::size_t at = 0; at < n; ++at) lw_.push_back(log_weights_[idx[at]]);
  rows_.clear();
  rows_.reserve(8 * n);
  for (std::size_t at = 0; at < n; ++at) {
    const Pose& k = poses_[idx[at]];
    const Vec3 p = k.p - origin_;
    const double v[8] = {2.0 * a * p.x(), 2.0 * a * p.y(), 2.0 * a * p.z(), kappa_ * k.q.w(),
                         kappa_ * k.q.x(), kappa_ * k.q.y(), kappa_ * k.q.z(), a * p.squaredNorm() + kappa_};
    rows_.insert(rows_.end(), v, v + 8);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> leaves;  // [begin, end), in tree order
  for (const Node& leaf : nodes_)
    if (leaf.left < 0) leaves.emplace_back(leaf.begin, leaf.end);
  std::sort(leaves.begin(), leaves.end());
  block_.clear();
  block_.reserve(8 * n);
  for (const auto& [lb, le] : leaves)
    for (int comp = 0; comp < 8; ++comp)
      for (std::uint32_t at = lb; at < le; ++at) block_.push_back(rows_[8 * static_cast<std::size_t>(at) + comp]);
}

double QueryDensity::finish(double sum) const {
  if (!(sum > 0.0)) return floor_log_;
  return std::max(floor_log_, log_norm_ + std::log(sum));
}

// The kernel distance of Eq. 21's terms, w_j e^{-d2}, d2 = |dp|^2 / (2 sigma^2) + kappa (1 - |q.q'|)
// (|.| because q and -q are one rotation), for the kernels of leaf n into d2. Expanded as
// d2 = c_j + a |x|^2 - P_j.x - |Q_j.q'| with P_j = 2 a p_j, Q_j = kappa q_j and
// c_j = a |p_j|^2 + kappa, positions relative to the kernels' centre origin_ so that no large
// terms cancel (the rounding stays ~1e-15 in d2): 15 operations per kernel instead of 22, in a
// loop the compiler vectorises (unit stride, no aliasing, no branches). The reference keeps the
// direct form, so the two differ by rounding only.
inline void QueryDensity::leafDistances(const Node& n, const double* r, double ax2, double* d2) const {
  const std::uint32_t m = n.end - n.begin;
  const double* __restrict base = &block_[8 * static_cast<std::size_t>(n.begin)];
  const double *__restrict px = base, *__restrict py = base + m, *__restrict pz = base + 2 * m,
               *__restrict qw = base + 3 * m, *__restrict qx = base + 4 * m, *__restrict qy = base + 5 * m,
               *__restrict qz = base + 6 * m, *__restrict cc = base + 7 * m;
  for (std::uint32_t i = 0; i < m; ++i)
    d2[i] = cc[i] + ax2 - (px[i] * r[0] + py[i] * r[1] + pz[i] * r[2]) -
            std::abs(qw[i] * r[3] + qx[i] * r[4] + qy[i] * r[5] + qz[i] * r[6]);
}

// The children of inner node n whose bounds are within limit, the nearer one on top (visited
// first: with a cap, near kernels found early shrink the threshold sooner).
inline void QueryDensity::pushChildren(const Node& n, const double* s, double a, double limit, StackEntry* stack,
                                       int& top) const {
  const double bl = lowerBound(nodes_[static_cast<std::size_t>(n.left)], s, a);
  const double br = lowerBound(nodes_[static_cast<std::size_t>(n.left) + 1], s, a);
  const StackEntry l{n.left, bl}, r{n.left + 1, br};
  const StackEntry& near = bl <= br ? l : r;
  const StackEntry& far = bl <= br ? r : l;
  if (far.bound <= limit) stack[top++] = far;
  if (near.bound <= limit) stack[top++] = near;
}

template <class Leaf>
inline void QueryDensity::walkInOrder(const double* s, double a, double limit, Leaf&& leaf) const {
  StackEntry stack[kStackSize];
  int top = 0;
  if (lowerBound(nodes_[0], s, a) <= limit) stack[top++] = {0, 0.0};
  while (top > 0) {
    const Node& n = nodes_[static_cast<std::size_t>(stack[--top].node)];
    if (n.left < 0) {
      leaf(n);
      continue;
    }
    const std::int32_t l = n.left;
    if (lowerBound(nodes_[static_cast<std::size_t>(l) + 1], s, a) <= limit) stack[top++] = {l + 1, 0.0};
    if (lowerBound(nodes_[static_cast<std::size_t>(l)], s, a) <= limit) stack[top++] = {l, 0.0};
  }
}

namespace {
// The sum of e^{x_i} over a run of exponents, added in order: the exps first (a loop that
// vectorises: expNonPositive has no branches), then the sequential sum (floating-point sums
// are never reassociated), so the value is the same as adding each term as it is made.
inline void addExps(const double* x, int n, double* tmp, double& sum) {
  for (int i = 0; i < n; ++i) tmp[i] = expNonPositive(x[i]);
  for (int i = 0; i < n; ++i) sum += tmp[i];
}
struct Neighbour {  // trivially constructible: the cap's heap lives uninitialised on the stack
  double d2;
  std::uint32_t j;     // kernel index: tree order in the fast path, kernels() order in the reference
  std::uint32_t rank;  // kernels() index, the tie-break of both
};
bool nearer(const Neighbour& x, const Neighbour& y) { return x.d2 < y.d2 || (x.d2 == y.d2 && x.rank < y.rank); }

// What a search does with each leaf it scans, shared by the exact search and the bounded one.
// Every term within the cut-off, summed: the leaf's exponents are compacted branch-free (every
// one is written, the count advances only within the cut-off: a branch here is mispredicted
// about half the time) and their exps added in blocks of at least 64.
struct AllWithin {
  static constexpr int kBlock = 64;
  double exponents[kBlock + kLeafSize], tmp[kBlock + kLeafSize];
  int pending = 0;
  double sum = 0.0;
  [[gnu::always_inline]] inline void add(const double* lw, const double* d2, std::uint32_t m, double cutoff) {
    for (std::uint32_t i = 0; i < m; ++i) {
      exponents[pending] = lw[i] - d2[i];
      pending += d2[i] <= cutoff;
    }
    if (pending >= kBlock) {
      addExps(exponents, pending, tmp, sum);
      pending = 0;
    }
  }
  [[gnu::always_inline]] inline double total() {
    addExps(exponents, pending, tmp, sum);
    pending = 0;
    return sum;
  }
};
// The k nearest within the threshold tau (the cut-off at first): candidates are collected
// branch-free; whenever 2k have piled up, nth_element keeps the k nearest and tau drops to the
// k-th distance (ties stay in: they are settled by index at the end), so the search can skip
// nodes farther than that. Amortised O(1) per candidate, against O(log k) and a mispredicted
// branch for a heap. Indices are tree positions; `less` orders by distance, then kernel index.
template <class Less>
struct NearestK {
  Neighbour buf[2 * QueryDensity::kMaxNeighbours + kLeafSize];  // uninitialised: written before read
  std::uint32_t count = 0, k;
  double tau;
  Less less;
  NearestK(std::uint32_t k_, double cutoff, Less l) : k(k_), tau(cutoff), less(l) {}
  [[gnu::always_inline]] inline void add(const double* d2, std::uint32_t begin, std::uint32_t m) {
    for (std::uint32_t i = 0; i < m; ++i) {
      buf[count] = {d2[i], begin + i, 0};
      count += d2[i] <= tau;
    }
    if (count >= 2 * k) {
      std::nth_element(buf, buf + (k - 1), buf + count, less);
      count = k;
      tau = buf[k - 1].d2;
    }
  }
  [[gnu::always_inline]] inline double total(const double* lw) {
    if (count > k) {
      std::nth_element(buf, buf + (k - 1), buf + count, less);
      count = k;
    }
    double sum = 0.0;
    for (std::uint32_t i = 0; i < count; ++i) sum += expNonPositive(lw[buf[i].j] - buf[i].d2);
    return sum;
  }
};
}  // namespace

// log Q(s) over the kernels with d2 <= cutoff (and, with a cap, the k nearest of them). Depth
// first over the tree, nearer child first; a node is skipped when its lower bound exceeds the
// threshold: the cut-off, or with a full cap the k-th nearest distance found so far (so the search
// radius shrinks as K_Q grows and the cost stays near k + log K_Q). Terms w_j e^{-d2} are summed
// directly: the weights are normalised (log w_j <= 0) and d2 <= cutoff, so nothing overflows,
// and the inline expNonPositive is within a few ulp of std::exp (the reference's): test_fast_paths.
// Compiled for AVX2 and AVX-512 as well (core/simd.hpp), with the same values.
POEGRASP_HOT_CLONES double QueryDensity::logDensity(const Pose& pose, int cap) const {
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  // Bounds in world coordinates (s), kernel distances relative to origin_ (r, ax2).
  const double s[7] = {pose.p.x(), pose.p.y(), pose.p.z(), pose.q.w(), pose.q.x(), pose.q.y(), pose.q.z()};
  const Vec3 rel = pose.p - origin_;
  const double r[7] = {rel.x(), rel.y(), rel.z(), s[3], s[4], s[5], s[6]};
  const double ax2 = a * rel.squaredNorm();
  if (cap <= 0) {
    // Left child first (no threshold shrinks here, so the order costs nothing): the terms are
    // added in ascending tree position, the order logDensityIn adds them in too.
    AllWithin acc;
    walkInOrder(s, a, cutoff_ + kSlack, [&](const Node& n) {
      double d2[kLeafSize];
      leafDistances(n, r, ax2, d2);
      acc.add(&lw_[n.begin], d2, n.end - n.begin, cutoff_);
    });
    return finish(acc.total());
  }
  StackEntry stack[kStackSize];
  int top = 0;
  const double root_bound = lowerBound(nodes_[0], s, a);
  if (root_bound > cutoff_ + kSlack) return floor_log_;
  stack[top++] = {0, root_bound};
  // Capped: the threshold shrinks to the k-th nearest distance found so far (NearestK).
  const auto by_distance = [this](const Neighbour& x, const Neighbour& y) {
    return x.d2 < y.d2 || (x.d2 == y.d2 && order_[x.j] < order_[y.j]);
  };
  NearestK<decltype(by_distance)> near(static_cast<std::uint32_t>(std::min(cap, kMaxNeighbours)), cutoff_, by_distance);
  while (top > 0) {
    const StackEntry en = stack[--top];
    if (en.bound > near.tau + kSlack) continue;  // tau may have dropped since the push
    const Node& n = nodes_[static_cast<std::size_t>(en.node)];
    if (n.left < 0) {
      double d2[kLeafSize];
      leafDistances(n, r, ax2, d2);
      near.add(d2, n.begin, n.end - n.begin);
      continue;
    }
    pushChildren(n, s, a, near.tau + kSlack, stack, top);
  }
  return finish(near.total(lw_.data()));
}

namespace {
// covers() accepts d2 up to R^2 + this (the rounding of |q.q| alone is ~1e-16 kappa), so that even a
// list of radius 0 covers its own anchor; the list is made for that radius.
constexpr double kCoverSlack = 1e-12;
}  // namespace

// The uncapped search's walk (left to right) with the list's threshold (sqrt(C) + R)^2: each
// leaf's kernels within it are appended (in tree order) and those within the cut-off summed as
// logDensity sums them. The threshold keeps 1e-6 of slack over the rounding of d2 (~1e-12 here
// and in covers()), so a kernel the fast path counts at a covered pose is never left out.
POEGRASP_HOT_CLONES double QueryDensity::neighbourhood(const Pose& anchor, double reach, double turn,
                                                       Neighbourhood& hood) const {
  if (!(reach >= 0.0) || !(turn >= 0.0 && turn <= M_PI))
    throw InputError("query density: a neighbourhood needs reach >= 0 m and a turn in [0, pi] rad");
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  const double radius2 = a * reach * reach + kappa_ * (1.0 - std::cos(0.5 * turn));
  const double list_limit = square(std::sqrt(cutoff_) + std::sqrt(radius2 + kCoverSlack)) + 1e-6;
  const double s[7] = {anchor.p.x(), anchor.p.y(), anchor.p.z(), anchor.q.w(), anchor.q.x(), anchor.q.y(), anchor.q.z()};
  for (int d = 0; d < 7; ++d) hood.anchor[d] = s[d];
  hood.radius2 = radius2;
  hood.kernels.clear();
  const Vec3 rel = anchor.p - origin_;
  const double r[7] = {rel.x(), rel.y(), rel.z(), s[3], s[4], s[5], s[6]};
  const double ax2 = a * rel.squaredNorm();
  AllWithin acc;
  walkInOrder(s, a, list_limit, [&](const Node& n) {
    const std::uint32_t m = n.end - n.begin;
    double d2[kLeafSize];
    leafDistances(n, r, ax2, d2);
    acc.add(&lw_[n.begin], d2, m, cutoff_);
    std::size_t count = hood.kernels.size();
    hood.kernels.resize(count + m);
    std::uint32_t* __restrict out = hood.kernels.data();
    for (std::uint32_t i = 0; i < m; ++i) {
      out[count] = n.begin + i;
      count += d2[i] <= list_limit;
    }
    hood.kernels.resize(count);
  });
  return finish(acc.total());
}

bool QueryDensity::covers(const Neighbourhood& hood, const Pose& pose) const {
  if (hood.radius2 < 0.0) return false;
  const double* c = hood.anchor;
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  const double dp2 = square(pose.p.x() - c[0]) + square(pose.p.y() - c[1]) + square(pose.p.z() - c[2]);
  const double dot = std::abs(pose.q.w() * c[3] + pose.q.x() * c[4] + pose.q.y() * c[5] + pose.q.z() * c[6]);
  return a * dp2 + kappa_ * (1.0 - std::min(1.0, dot)) <= hood.radius2 + kCoverSlack;
}

namespace {
// d2 of kernels js[begin, end) from their rows, in the expression and order of leafDistances.
inline void rowDistances(const double* __restrict rows, const std::uint32_t* __restrict js, std::uint32_t begin,
                         std::uint32_t end, const double* r, double ax2, double* __restrict d2) {
  for (std::uint32_t i = begin; i < end; ++i) {
    const double* x = rows + 8 * static_cast<std::size_t>(js[i]);
    d2[i] = x[7] + ax2 - (x[0] * r[0] + x[1] * r[1] + x[2] * r[2]) - std::abs(x[3] * r[3] + x[4] * r[4] + x[5] * r[5] + x[6] * r[6]);
  }
}
#ifdef POEGRASP_X86_DISPATCH
// The same, eight kernels at a time: eight rows (one 64-byte load each) transposed in registers to
// the eight figures of eight kernels, then the same operations in the same order lane by lane
// (no fused multiply-adds), so the same bits. The compiler emulates the gather with scalar loads
// (4.3 ns a kernel); this is one load a kernel.
// GCC 12's avx512fintrin.h passes _mm512_undefined_pd() as the unpacks' masked-off source, which
// -Wmaybe-uninitialized reports inside the header; nothing here is read uninitialised.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f"))) void rowDistances512(const double* rows, const std::uint32_t* js, std::uint32_t m,
                                                        const double* r, double ax2, double* d2) {
  const __m512i ia = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), ib = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512i ic = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), id = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  __m512d rv[7];
  for (int d = 0; d < 7; ++d) rv[d] = _mm512_set1_pd(r[d]);
  const __m512d vax2 = _mm512_set1_pd(ax2);
  std::uint32_t i = 0;
  for (; i + 8 <= m; i += 8) {
    __m512d x[8];
    for (int k = 0; k < 8; ++k) x[k] = _mm512_loadu_pd(rows + 8 * static_cast<std::size_t>(js[i + k]));
    // x[k][c] -> v[c][k]: pairs, then 128-bit lanes, then 256-bit halves.
    const __m512d t0 = _mm512_unpacklo_pd(x[0], x[1]), t1 = _mm512_unpackhi_pd(x[0], x[1]);
    const __m512d t2 = _mm512_unpacklo_pd(x[2], x[3]), t3 = _mm512_unpackhi_pd(x[2], x[3]);
    const __m512d t4 = _mm512_unpacklo_pd(x[4], x[5]), t5 = _mm512_unpackhi_pd(x[4], x[5]);
    const __m512d t6 = _mm512_unpacklo_pd(x[6], x[7]), t7 = _mm512_unpackhi_pd(x[6], x[7]);
    const __m512d u0 = _mm512_permutex2var_pd(t0, ia, t2), u1 = _mm512_permutex2var_pd(t1, ia, t3);
    const __m512d u2 = _mm512_permutex2var_pd(t0, ib, t2), u3 = _mm512_permutex2var_pd(t1, ib, t3);
    const __m512d u4 = _mm512_permutex2var_pd(t4, ia, t6), u5 = _mm512_permutex2var_pd(t5, ia, t7);
    const __m512d u6 = _mm512_permutex2var_pd(t4, ib, t6), u7 = _mm512_permutex2var_pd(t5, ib, t7);
    const __m512d px = _mm512_permutex2var_pd(u0, ic, u4), qx = _mm512_permutex2var_pd(u0, id, u4);
    const __m512d py = _mm512_permutex2var_pd(u1, ic, u5), qy = _mm512_permutex2var_pd(u1, id, u5);
    const __m512d pz = _mm512_permutex2var_pd(u2, ic, u6), qz = _mm512_permutex2var_pd(u2, id, u6);
    const __m512d qw = _mm512_permutex2var_pd(u3, ic, u7), cc = _mm512_permutex2var_pd(u3, id, u7);
    const __m512d dp = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(px, rv[0]), _mm512_mul_pd(py, rv[1])), _mm512_mul_pd(pz, rv[2]));
    const __m512d dq = _mm512_add_pd(
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(qw, rv[3]), _mm512_mul_pd(qx, rv[4])), _mm512_mul_pd(qy, rv[5])),
        _mm512_mul_pd(qz, rv[6]));
    _mm512_storeu_pd(d2 + i, _mm512_sub_pd(_mm512_sub_pd(_mm512_add_pd(cc, vax2), dp), _mm512_abs_pd(dq)));
  }
  rowDistances(rows, js, i, m, r, ax2, d2);
}
#pragma GCC diagnostic pop
// The same with AVX2, four kernels at a time: each row in two 32-byte loads (figures 0-3 and
// 4-7), two 4 x 4 transposes, then the same operations in the same order. Without it the AVX2
// clone gathered with scalar loads, 4.3 ns a kernel: most of an annealing step on a CPU
// without AVX-512 (docs/performance.md, Update 14).
// a, b, c, d: figures 0-3 (or 4-7) of four kernels -> f[k]: figure k of the four.
__attribute__((target("avx2"), always_inline)) inline void transpose4(__m256d a, __m256d b, __m256d c, __m256d d,
                                                                     __m256d* f) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  f[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  f[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  f[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  f[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
__attribute__((target("avx2"))) void rowDistances256(const double* rows, const std::uint32_t* js, std::uint32_t m,
                                                     const double* r, double ax2, double* d2) {
  __m256d rv[7];
  for (int d = 0; d < 7; ++d) rv[d] = _mm256_set1_pd(r[d]);
  const __m256d vax2 = _mm256_set1_pd(ax2);
  const __m256d sign = _mm256_set1_pd(-0.0);
  std::uint32_t i = 0;
  for (; i + 4 <= m; i += 4) {
    const double* x0 = rows + 8 * static_cast<std::size_t>(js[i]);
    const double* x1 = rows + 8 * static_cast<std::size_t>(js[i + 1]);
    const double* x2 = rows + 8 * static_cast<std::size_t>(js[i + 2]);
    const double* x3 = rows + 8 * static_cast<std::size_t>(js[i + 3]);
    __m256d f[8];
    transpose4(_mm256_loadu_pd(x0), _mm256_loadu_pd(x1), _mm256_loadu_pd(x2), _mm256_loadu_pd(x3), f);
    transpose4(_mm256_loadu_pd(x0 + 4), _mm256_loadu_pd(x1 + 4), _mm256_loadu_pd(x2 + 4), _mm256_loadu_pd(x3 + 4), f + 4);
    const __m256d dp = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(f[0], rv[0]), _mm256_mul_pd(f[1], rv[1])), _mm256_mul_pd(f[2], rv[2]));
    const __m256d dq = _mm256_add_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(f[3], rv[3]), _mm256_mul_pd(f[4], rv[4])), _mm256_mul_pd(f[5], rv[5])),
        _mm256_mul_pd(f[6], rv[6]));
    _mm256_storeu_pd(d2 + i, _mm256_sub_pd(_mm256_sub_pd(_mm256_add_pd(f[7], vax2), dp), _mm256_andnot_pd(sign, dq)));
  }
  rowDistances(rows, js, i, m, r, ax2, d2);
}
#else
inline void rowDistances256(const double* rows, const std::uint32_t* js, std::uint32_t m, const double* r, double ax2,
                            double* d2) {
  rowDistances(rows, js, 0, m, r, ax2, d2);
}
inline void rowDistances512(const double* rows, const std::uint32_t* js, std::uint32_t m, const double* r, double ax2,
                            double* d2) {
  rowDistances(rows, js, 0, m, r, ax2, d2);
}
#endif
// rowDistances on the widest instruction set this CPU has (each gives the same bits).
inline void listDistances(const double* rows, const std::uint32_t* js, std::uint32_t m, const double* r, double ax2,
                          double* d2) {
#ifdef POEGRASP_X86_DISPATCH
  static const bool avx512 = __builtin_cpu_supports("avx512f"), avx2 = __builtin_cpu_supports("avx2");
#else
  constexpr bool avx512 = false, avx2 = false;
#endif
  if (avx512) rowDistances512(rows, js, m, r, ax2, d2);
  else if (avx2) rowDistances256(rows, js, m, r, ax2, d2);
  else rowDistances(rows, js, 0, m, r, ax2, d2);
}
}  // namespace

// The kernels of the hood in chunks: their distances from the rows (the expression of
// leafDistances, so the same bits), then the terms within the cut-off compacted and added in
// order as in the uncapped search (AllWithin): the same sum, bit for bit.
POEGRASP_HOT_CLONES double QueryDensity::logDensityIn(const Neighbourhood& hood, const Pose& pose) const {
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  const Vec3 rel = pose.p - origin_;
  const double r[7] = {rel.x(), rel.y(), rel.z(), pose.q.w(), pose.q.x(), pose.q.y(), pose.q.z()};
  const double ax2 = a * rel.squaredNorm();
  AllWithin acc;
  const std::uint32_t* list = hood.kernels.data();
  const std::size_t total = hood.kernels.size();
  const double* __restrict lw = lw_.data();
  double d2[kLeafSize], w[kLeafSize];
  for (std::size_t at = 0; at < total; at += kLeafSize) {
    const std::uint32_t m = static_cast<std::uint32_t>(std::min<std::size_t>(kLeafSize, total - at));
    const std::uint32_t* __restrict js = list + at;
    listDistances(rows_.data(), js, m, r, ax2, d2);
    for (std::uint32_t i = 0; i < m; ++i) w[i] = lw[js[i]];
    acc.add(w, d2, m, cutoff_);
  }
  return finish(acc.total());
}

// Priority search (FLANN's): descend from the most promising branch to a leaf along the nearer
// child, queueing every sibling within the threshold by its bound; scan the leaf; resume from the
// queued branch of smallest bound. After max_leaves leaves the search stops: the leaves left
// unvisited hold farther kernels by their bounds, though not provably so (a loose bound can hide
// a near kernel behind a far one), which is the approximation. The candidates and the threshold
// are kept as in the exact capped search above; without a cap the threshold is the cut-off and
// the exps of the kernels found are summed in blocks, as in the uncapped search.
POEGRASP_HOT_CLONES double QueryDensity::logDensityBounded(const Pose& pose, int cap, int max_leaves,
                                                           bool* exact) const {
  if (max_leaves < 1) throw InputError("query density: max_leaves must be >= 1");
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  const double s[7] = {pose.p.x(), pose.p.y(), pose.p.z(), pose.q.w(), pose.q.x(), pose.q.y(), pose.q.z()};
  const Vec3 rel = pose.p - origin_;
  const double r[7] = {rel.x(), rel.y(), rel.z(), s[3], s[4], s[5], s[6]};
  const double ax2 = a * rel.squaredNorm();
  if (exact) *exact = true;
  const double root_bound = lowerBound(nodes_[0], s, a);
  if (root_bound > cutoff_ + kSlack) return floor_log_;
  // The queue of branches; reused by each thread's calls (no allocation once it has grown).
  thread_local std::vector<StackEntry> heap;
  heap.clear();
  const auto later = [](const StackEntry& x, const StackEntry& y) {
    return x.bound > y.bound || (x.bound == y.bound && x.node > y.node);
  };
  heap.push_back({0, root_bound});
  const auto by_distance = [this](const Neighbour& x, const Neighbour& y) {
    return x.d2 < y.d2 || (x.d2 == y.d2 && order_[x.j] < order_[y.j]);
  };
  // Only one of the two is used; both are plain stack arrays (nothing is initialised).
  AllWithin all;
  NearestK<decltype(by_distance)> near(cap > 0 ? static_cast<std::uint32_t>(std::min(cap, kMaxNeighbours)) : 1,
                                       cutoff_, by_distance);
  const bool capped = cap > 0;
  int leaves = 0;
  while (!heap.empty()) {
    if (heap.front().bound > near.tau + kSlack) {  // the nearest branch left is beyond the threshold
      heap.clear();
      break;
    }
    if (leaves == max_leaves) break;
    std::pop_heap(heap.begin(), heap.end(), later);
    const Node* n = &nodes_[static_cast<std::size_t>(heap.back().node)];
    heap.pop_back();
    while (n && n->left >= 0) {
      const Node& l = nodes_[static_cast<std::size_t>(n->left)];
      const Node& rt = nodes_[static_cast<std::size_t>(n->left) + 1];
      const double bl = lowerBound(l, s, a), br = lowerBound(rt, s, a);
      const bool left_near = bl <= br;
      const StackEntry far{left_near ? n->left + 1 : n->left, left_near ? br : bl};
      if (far.bound <= near.tau + kSlack) {
        heap.push_back(far);
        std::push_heap(heap.begin(), heap.end(), later);
      }
      n = (left_near ? bl : br) <= near.tau + kSlack ? (left_near ? &l : &rt) : nullptr;
    }
    if (!n) continue;
    ++leaves;
    double d2[kLeafSize];
    leafDistances(*n, r, ax2, d2);
    if (capped) near.add(d2, n->begin, n->end - n->begin);
    else all.add(&lw_[n->begin], d2, n->end - n->begin, cutoff_);
  }
  if (exact) *exact = heap.empty() || heap.front().bound > near.tau + kSlack;
  return finish(capped ? near.total(lw_.data()) : all.total());
}

// Brute force over kernels() in their own order, with the direct form of the kernel distance and
// std::exp; the same cut-off and cap rule. Shares nothing with the fast path but the weights.
double QueryDensity::logDensityReference(const Pose& pose, int cap) const {
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  std::vector<Neighbour> within;
  for (std::size_t j = 0; j < poses_.size(); ++j) {
    const Pose& k = poses_[j];
    const double dot = std::abs(k.q.w() * pose.q.w() + k.q.x() * pose.q.x() + k.q.y() * pose.q.y() + k.q.z() * pose.q.z());
    const double d2 = a * (k.p - pose.p).squaredNorm() + kappa_ * (1.0 - std::min(1.0, dot));
    if (d2 <= cutoff_) within.push_back({d2, static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(j)});
  }
  if (cap > 0 && within.size() > static_cast<std::size_t>(cap)) {
    std::nth_element(within.begin(), within.begin() + cap, within.end(), nearer);
    within.resize(static_cast<std::size_t>(cap));
  }
  double sum = 0.0;
  for (const Neighbour& x : within) sum += std::exp(log_weights_[x.j] - x.d2);
  return finish(sum);
}

// The gradient of Eq. 21's log: with t_j = log w_j - d2_j over the kernels kept and s_j their
// softmax, d log Q = -sum_j s_j d(d2_j). From a kernel's row (P = 2 a p_j, Q = kappa q_j, c; p
// relative to origin_): d2 = c + a |x|^2 - P.x - |Q.q|, so d(d2)/dx = 2 a x - P, and for q' =
// exp(w/2) q (the quaternion of exp([w]x) R), d(Q.q')/dw at w = 0 is
// (q_w Q_u - Q_w q_u + q_u x Q_u) / 2 (u: the vector parts).
double QueryDensity::logDensityGradient(const Pose& pose, int cap, const Neighbourhood* hood, Vec3& d_p, Vec3& d_w) const {
  d_p.setZero();
  d_w.setZero();
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  const Vec3 x = pose.p - origin_;
  const double ax2 = a * x.squaredNorm();
  const double qw = pose.q.w();
  const Vec3 qu(pose.q.x(), pose.q.y(), pose.q.z());
  struct Term {
    double t, d2;
    std::uint32_t at;
  };
  thread_local std::vector<Term> terms;
  thread_local std::vector<std::uint32_t> every;  // 0 .. K_Q - 1: the list when there is no hood
  terms.clear();
  const bool use_hood = cap <= 0 && hood && covers(*hood, pose);
  const std::uint32_t n = static_cast<std::uint32_t>(rows_.size() / 8);
  if (!use_hood && every.size() != n) {
    every.resize(n);
    for (std::uint32_t j = 0; j < n; ++j) every[j] = j;
  }
  const std::uint32_t* list = use_hood ? hood->kernels.data() : every.data();
  const std::size_t total = use_hood ? hood->kernels.size() : n;
  // The distances as logDensityIn computes them (the same bits), in chunks: the same kernels
  // are kept as in the value.
  const double r[7] = {x.x(), x.y(), x.z(), qw, qu.x(), qu.y(), qu.z()};
  double d2[kLeafSize];
  for (std::size_t at = 0; at < total; at += kLeafSize) {
    const std::uint32_t m = static_cast<std::uint32_t>(std::min<std::size_t>(kLeafSize, total - at));
    const std::uint32_t* js = list + at;
    listDistances(rows_.data(), js, m, r, ax2, d2);
    for (std::uint32_t i = 0; i < m; ++i)
      if (d2[i] <= cutoff_) terms.push_back({lw_[js[i]] - d2[i], d2[i], js[i]});
  }
  if (cap > 0 && terms.size() > static_cast<std::size_t>(cap)) {
    // logDensity's cap rule: the nearest by d2, ties to the lower kernels() index.
    std::nth_element(terms.begin(), terms.begin() + cap, terms.end(), [this](const Term& l, const Term& r) {
      return l.d2 < r.d2 || (l.d2 == r.d2 && order_[l.at] < order_[r.at]);
    });
    terms.resize(static_cast<std::size_t>(cap));
  }
  if (terms.empty()) return floor_log_;
  double top = terms[0].t;
  for (const Term& k : terms) top = std::max(top, k.t);
  double sum = 0.0;
  Vec3 gp = Vec3::Zero(), gw = Vec3::Zero();
  for (const Term& k : terms) {
    const double s = std::exp(k.t - top);
    const double* row = rows_.data() + 8 * static_cast<std::size_t>(k.at);
    const Vec3 P(row[0], row[1], row[2]);
    const double Qw = row[3];
    const Vec3 Qu(row[4], row[5], row[6]);
    const double dot = Qw * qw + Qu.dot(qu);
    const double sign = dot < 0 ? -1.0 : 1.0;
    sum += s;
    gp -= s * (2.0 * a * x - P);
    gw += s * sign * 0.5 * (qw * Qu - Qw * qu + qu.cross(Qu));  // -d(d2)/dw = +d|Q.q|/dw
  }
  const double value = log_norm_ + top + std::log(sum);
  if (!(value > floor_log_)) return floor_log_;  // finish(): the floor is flat
  d_p = gp / sum;
  d_w = gw / sum;
  return value;
}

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
  ContactModel::Scratch scratch;  // the conditional's terms, reused by every sample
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
        double log_m = 0.0;  // log M_i(r) at the widened bandwidth, from the same pass
        if (!model.sampleConditional(r, rng, u, scale, &log_m, &scratch)) continue;  // u ~ M_i(u | r)
        poses[j] = v * u;                                                   // s = v o u
        weights[j] = std::exp(scale == 1.0 ? log_m : model.logMarginal(r));  // w = M_i(r)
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
