#include "lib/assign/jpda_marginals.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/assign/hungarian.h"

namespace uavtrack::assign {
namespace {

// ---------------------------------------------------------------------------
// Numbers that keep their binary exponent apart.
//
// Weights may span the whole double range (the associator passes likelihood
// ratios up to e^600), so a product over a few tracks overflows. Splitting a
// positive x into x = m * 2^e, m in [0.5, 1), and multiplying mantissas and
// adding exponents keeps every product exact to rounding at any magnitude;
// powers of two rescale without rounding at all.

struct SplitDouble {
  double mantissa = 0.5;  // [0.5, 1)
  int exponent = 1;       // 0.5 * 2^1 = 1
};

SplitDouble Split(double x) {
  SplitDouble s;
  s.mantissa = std::frexp(x, &s.exponent);
  return s;
}

SplitDouble Times(SplitDouble a, SplitDouble b) {
  int e = 0;
  const double m = std::frexp(a.mantissa * b.mantissa, &e);  // product in [0.25, 1)
  return {m, a.exponent + b.exponent + e};
}

// ---------------------------------------------------------------------------
// Union-find over the tracks and measurements of one gating graph, with the
// number of tracks and of measurements below each root.

class Components {
 public:
  Components(int tracks, int measurements)
      : tracks_(tracks),
        parent_(tracks + measurements),
        track_count_(tracks + measurements, 0),
        measurement_count_(tracks + measurements, 0) {
    std::iota(parent_.begin(), parent_.end(), 0);
    for (int v = 0; v < tracks + measurements; ++v) (v < tracks ? track_count_ : measurement_count_)[v] = 1;
  }
  int TrackNode(int i) const { return i; }
  int MeasurementNode(int j) const { return tracks_ + j; }

  int Find(int v) {
    while (parent_[v] != v) {
      parent_[v] = parent_[parent_[v]];  // path halving
      v = parent_[v];
    }
    return v;
  }
  // The smaller side (tracks or measurements) of the union of two roots.
  int MergedSmallerSide(int a, int b) const {
    return std::min(track_count_[a] + track_count_[b], measurement_count_[a] + measurement_count_[b]);
  }
  void Union(int a, int b) {     // a, b: distinct roots
    if (a > b) std::swap(a, b);  // keep the smaller id: deterministic roots
    parent_[b] = a;
    track_count_[a] += track_count_[b];
    measurement_count_[a] += measurement_count_[b];
  }

 private:
  int tracks_;
  std::vector<int> parent_;
  std::vector<int> track_count_, measurement_count_;
};

// ---------------------------------------------------------------------------
// Exact marginals: the layered recursion.
//
// In symmetric form, with w'(i, j) = weight(i, j) / miss(i), a joint event
// weighs the product of w' over its pairs (times the constant product of all
// misses): a track taking nothing and a measurement left over both weigh 1.
// Whichever side is larger becomes the "outer" side, walked item by item; the
// smaller "inner" side is a bitmask of the items already used. For outer item
// k and inner set S,
//   f_k(S) = weight of the partial events of outer 0..k-1 using exactly S,
//   g_k(S) = weight of the partial events of outer k..K-1 avoiding S,
// and the events in which k takes inner j weigh
//   sum over S without j of f_k(S) w'(k, j) g_{k+1}(S + j),
// those in which it takes none sum over S of f_k(S) g_{k+1}(S). Normalising
// these per outer item by their own total gives its row exactly, and any
// per-layer scale of f or g cancels.
//
// Range. f and g can span more than a double between states of one layer
// (six measurements competing for two tracks at w' = 1e200: the empty set
// weighs 1, the full one 1e400, and both matter), so scaling a layer by its
// maximum alone is not enough. The weights are therefore first brought to
// a reduced form by optimal dual potentials of the maximum-weight matching
// with log2 weights (integers P_k >= 0 per outer item, Q_j >= 0 per inner
// item, P_k + Q_j >= log2 w'(k, j), equality on the matching's pairs, zero
// on its unmatched items): pair weights become w' 2^-(P+Q) <= 1, an outer
// item taking none 2^-P <= 1 and an inner item left over 2^-Q <= 1. Every
// event is multiplied by the same power of two, so the marginals do not
// change and no rounding is added, but now every factor is at most 1 and
// the best event weighs more than 4^-s. So the total is at least 4^-s while
// no state value exceeds the number of events (well within range for
// s <= 20), and a state that underflows to zero carries less than 2^-400 of
// the total: it cannot change a marginal at double precision. Each layer is
// still rescaled by a power of two near its maximum should it drift far
// from 1 (very long outer sides).
//
// The inner items are labelled in order of first appearance along the outer
// side, so the items reached after k outer items are a prefix of the labels
// and f_k, g_k live on the first 2^reach[k] masks: sparse clusters never
// touch the masks they cannot reach. Loops run over contiguous blocks of
// masks without bit j (the compiler vectorises the updates).

struct Layers {
  int outer = 0;                   // outer items with a gated pair
  int inner = 0;                   // inner items with a gated pair
  std::vector<int> outer_index;    // original index of each outer item
  std::vector<int> inner_index;    // original index of each inner label
  std::vector<std::uint32_t> adj;  // per outer item: its gated inner labels
  std::vector<int> reach;          // reach[k]: labels used by outer 0..k-1 (a prefix)
  std::vector<double> take;        // outer x inner, row-major: reduced w', 0 if not gated
  std::vector<double> skip;        // per outer item: reduced weight of taking none
  std::vector<double> idle;        // per inner label: reduced weight of staying unused
};

// Value of a pair outside the gate: never worth matching (its cost below,
// -value, is the solver's forbidden +infinity).
constexpr double kNoPair = -std::numeric_limits<double>::infinity();

// Optimal dual potentials of the maximum-weight (not necessarily perfect)
// bipartite matching with integer pair values `value` (outer x inner,
// kNoPair where not gated): outer_pot, inner_pot >= 0, their sum >= value on
// every pair, equal on the matching, 0 on unmatched items. SolveHungarian on
// rows = inner items, columns = outer items plus one "left over" column per
// inner item (cost 0 for its own row only), costs = -value; O(s^2 (k + s)).
// Every row can be assigned (to its own left-over column at least). The
// values are exponents of doubles (|value| < 2200) and s <= kMaxExactSide,
// so the solver computes these integer potentials exactly (hungarian.h). Its
// column potentials v are <= 0 and 0 on unmatched columns, so -v is a valid
// outer potential; its row potentials u give -u >= 0 for inner items matched
// to an outer item (their left-over column is unmatched) and 0 does for the
// others.
void MatchingPotentials(int outer, int inner, const std::vector<double>& value, std::vector<int>* outer_pot,
                        std::vector<int>* inner_pot) {
  HungarianCosts cost = HungarianCosts::Constant(inner, outer + inner, std::numeric_limits<double>::infinity());
  for (int j = 0; j < inner; ++j) {
    for (int k = 0; k < outer; ++k) cost(j, k) = -value[static_cast<std::size_t>(k) * inner + j];
    cost(j, outer + j) = 0.0;
  }
  const HungarianSolution solution = SolveHungarian(cost);
  outer_pot->resize(outer);
  inner_pot->resize(inner);
  for (int k = 0; k < outer; ++k) (*outer_pot)[k] = static_cast<int>(-solution.col_potential[k]);
  for (int j = 0; j < inner; ++j) (*inner_pot)[j] = static_cast<int>(std::max(0.0, -solution.row_potential[j]));
}

// The layered, reduced form of `problem` with tracks as the outer side when
// outer_is_tracks, measurements otherwise.
Layers MakeLayers(const JpdaProblem& problem, bool outer_is_tracks) {
  const int n = static_cast<int>(problem.weight.rows()), m = static_cast<int>(problem.weight.cols());
  const int outer_all = outer_is_tracks ? n : m, inner_all = outer_is_tracks ? m : n;
  auto weight = [&](int k, int j) { return outer_is_tracks ? problem.weight(k, j) : problem.weight(j, k); };
  auto miss = [&](int k, int j) { return problem.miss(outer_is_tracks ? k : j); };

  Layers layers;
  std::vector<int> label(inner_all, -1);
  for (int k = 0; k < outer_all; ++k) {
    bool gated = false;
    for (int j = 0; j < inner_all; ++j) {
      if (!(weight(k, j) > 0.0)) continue;
      gated = true;
      if (label[j] < 0) {
        label[j] = static_cast<int>(layers.inner_index.size());
        layers.inner_index.push_back(j);
      }
    }
    if (gated) layers.outer_index.push_back(k);
  }
  const int K = static_cast<int>(layers.outer_index.size()), s = static_cast<int>(layers.inner_index.size());
  layers.outer = K;
  layers.inner = s;

  // w' = ratio * 2^exponent, ratio in (0.5, 2), so log2 w' < exponent + 1.
  std::vector<double> ratio(static_cast<std::size_t>(K) * s, 0.0);
  std::vector<int> exponent(static_cast<std::size_t>(K) * s, 0);
  std::vector<double> value(static_cast<std::size_t>(K) * s, kNoPair);
  layers.adj.assign(K, 0);
  layers.reach.assign(K + 1, 0);
  for (int k = 0; k < K; ++k) {
    int reached = layers.reach[k];
    for (int j = 0; j < inner_all; ++j) {
      const double w = weight(layers.outer_index[k], j);
      if (!(w > 0.0)) continue;
      const int l = label[j];
      const SplitDouble a = Split(w), b = Split(miss(layers.outer_index[k], j));
      const std::size_t at = static_cast<std::size_t>(k) * s + l;
      ratio[at] = a.mantissa / b.mantissa;
      exponent[at] = a.exponent - b.exponent;
      value[at] = exponent[at] + 1;
      layers.adj[k] |= std::uint32_t{1} << l;
      reached = std::max(reached, l + 1);
    }
    layers.reach[k + 1] = reached;
  }

  std::vector<int> outer_pot, inner_pot;
  MatchingPotentials(K, s, value, &outer_pot, &inner_pot);
  layers.take.assign(static_cast<std::size_t>(K) * s, 0.0);
  layers.skip.resize(K);
  layers.idle.resize(s);
  for (int k = 0; k < K; ++k) {
    layers.skip[k] = std::ldexp(1.0, -outer_pot[k]);
    for (int l = 0; l < s; ++l) {
      const std::size_t at = static_cast<std::size_t>(k) * s + l;
      if (value[at] == kNoPair) continue;
      layers.take[at] = std::ldexp(ratio[at], exponent[at] - outer_pot[k] - inner_pot[l]);
    }
  }
  for (int l = 0; l < s; ++l) layers.idle[l] = std::ldexp(1.0, -inner_pot[l]);
  return layers;
}

// Calls f(lo, len) for the blocks of masks below 2^bits that do not contain
// bit j: the whole range when j >= bits, else runs of 2^j.
template <typename F>
void ForEachBlockWithout(int j, int bits, F&& f) {
  const std::size_t size = std::size_t{1} << bits;
  if (j >= bits) {
    f(std::size_t{0}, size);
    return;
  }
  const std::size_t run = std::size_t{1} << j;
  for (std::size_t lo = 0; lo < size; lo += 2 * run) f(lo, run);
}

// Divides by a power of two near the maximum when the maximum leaves a wide
// band around 1: exact, and keeps long outer sides within range. Reduction
// already bounds the values (see above), so this rarely fires.
void KeepInRange(double* x, std::size_t size) {
  const double top = *std::max_element(x, x + size);
  if (top <= 0.0 || (top < 0x1p400 && top > 0x1p-400)) return;
  const double scale = std::ldexp(1.0, -std::ilogb(top));
  for (std::size_t i = 0; i < size; ++i) x[i] *= scale;
}

template <typename Pred>
void ForEachBit(std::uint32_t bits, Pred&& f) {
  while (bits != 0) {
    f(__builtin_ctz(bits));
    bits &= bits - 1;
  }
}

struct LayerProbabilities {
  std::vector<double> take;  // outer x inner: P(outer k takes inner label j)
  std::vector<double> none;  // per outer item: P(it takes none)
  std::vector<double> idle;  // per inner label: P(it stays unused), if asked
};

std::size_t LayerSize(const Layers& L, int k) { return std::size_t{1} << L.reach[k]; }

// The backward layers g_1..g_K, one after the other in `values`.
struct BackwardLayers {
  std::vector<std::size_t> offset;  // g_k starts at offset[k]
  std::vector<double> values;

  const double* layer(int k) const { return values.data() + offset[k]; }
};

// g_K(S) = product of idle over the labels not in S (all labels are reached
// by then); g_k from g_{k+1} by outer item k taking none or one of its labels.
BackwardLayers BackwardSweep(const Layers& L) {
  const int K = L.outer, s = L.inner;
  BackwardLayers g;
  g.offset.assign(K + 2, 0);
  for (int k = 1; k <= K; ++k) g.offset[k + 1] = g.offset[k] + LayerSize(L, k);
  g.values.resize(g.offset[K + 1]);
  double* g_last = g.values.data() + g.offset[K];
  g_last[0] = 1.0;
  for (int j = 0; j < L.reach[K]; ++j) {
    const std::size_t half = std::size_t{1} << j;
    for (std::size_t S = 0; S < half; ++S) {
      g_last[S + half] = g_last[S];
      g_last[S] *= L.idle[j];
    }
  }
  for (int k = K - 1; k >= 1; --k) {
    const double* next = g.values.data() + g.offset[k + 1];
    double* cur = g.values.data() + g.offset[k];
    const std::size_t size = LayerSize(L, k);
    const double skip = L.skip[k];
    for (std::size_t S = 0; S < size; ++S) cur[S] = skip * next[S];
    ForEachBit(L.adj[k], [&](int j) {
      const double w = L.take[static_cast<std::size_t>(k) * s + j];
      const std::size_t bit = std::size_t{1} << j;
      ForEachBlockWithout(j, L.reach[k], [&](std::size_t lo, std::size_t len) {
        double* c = cur + lo;
        const double* nx = next + lo + bit;
        for (std::size_t t = 0; t < len; ++t) c[t] += w * nx[t];
      });
    });
    KeepInRange(cur, size);
  }
  return g;
}

// Row k of `out` from f_k and g_{k+1}: the events in which outer item k takes
// none and those in which it takes each of its labels, normalised by their
// total. take_sum: scratch of one entry per inner label.
void OuterMarginals(const Layers& L, int k, const std::vector<double>& f, const double* next_g,
                    std::vector<double>& take_sum, LayerProbabilities& out) {
  const int s = L.inner;
  const std::size_t size = LayerSize(L, k);
  double none = 0.0;
  for (std::size_t S = 0; S < size; ++S) none += f[S] * next_g[S];
  none *= L.skip[k];
  double total = none;
  ForEachBit(L.adj[k], [&](int j) {
    const std::size_t bit = std::size_t{1} << j;
    double sum = 0.0;
    ForEachBlockWithout(j, L.reach[k], [&](std::size_t lo, std::size_t len) {
      const double* fs = f.data() + lo;
      const double* gs = next_g + lo + bit;
      for (std::size_t t = 0; t < len; ++t) sum += fs[t] * gs[t];
    });
    take_sum[j] = sum * L.take[static_cast<std::size_t>(k) * s + j];
    total += take_sum[j];
  });
  out.none[k] = none / total;
  ForEachBit(L.adj[k], [&](int j) { out.take[static_cast<std::size_t>(k) * s + j] = take_sum[j] / total; });
}

// f_{k+1} from f_k: outer item k takes none or one of its labels.
void ForwardStep(const Layers& L, int k, const std::vector<double>& f, std::vector<double>& f_next) {
  const int s = L.inner;
  const std::size_t size = LayerSize(L, k);
  f_next.assign(LayerSize(L, k + 1), 0.0);
  const double skip = L.skip[k];
  for (std::size_t S = 0; S < size; ++S) f_next[S] = skip * f[S];
  ForEachBit(L.adj[k], [&](int j) {
    const double w = L.take[static_cast<std::size_t>(k) * s + j];
    const std::size_t bit = std::size_t{1} << j;
    ForEachBlockWithout(j, L.reach[k], [&](std::size_t lo, std::size_t len) {
      const double* fs = f.data() + lo;
      double* fn = f_next.data() + lo + bit;
      for (std::size_t t = 0; t < len; ++t) fn[t] += w * fs[t];
    });
  });
  KeepInRange(f_next.data(), f_next.size());
}

// P(inner label j unused) from the complete events f_K(S) g_K(S): sums of
// positive terms, so small probabilities keep their relative precision (1 -
// sum of the column would not).
void IdleMarginals(const Layers& L, const std::vector<double>& f_last, const double* g_last,
                   LayerProbabilities& out) {
  const std::size_t size = LayerSize(L, L.outer);
  std::vector<double> h(size);
  double total = 0.0;
  for (std::size_t S = 0; S < size; ++S) {
    h[S] = f_last[S] * g_last[S];
    total += h[S];
  }
  for (int j = 0; j < L.inner; ++j) {
    double sum = 0.0;
    ForEachBlockWithout(j, L.reach[L.outer], [&](std::size_t lo, std::size_t len) {
      for (std::size_t t = 0; t < len; ++t) sum += h[lo + t];
    });
    out.idle[j] = sum / total;
  }
}

LayerProbabilities SolveLayers(const Layers& L, bool want_idle) {
  const int K = L.outer, s = L.inner;
  LayerProbabilities out;
  out.take.assign(static_cast<std::size_t>(K) * s, 0.0);
  out.none.assign(K, 1.0);
  out.idle.assign(s, 1.0);
  if (K == 0) return out;

  const BackwardLayers g = BackwardSweep(L);
  // Forward sweep: marginals of outer item k from f_k and g_{k+1}, then f_{k+1}.
  std::vector<double> f(1, 1.0), f_next;
  std::vector<double> take_sum(s);
  for (int k = 0; k < K; ++k) {
    OuterMarginals(L, k, f, g.layer(k + 1), take_sum, out);
    ForwardStep(L, k, f, f_next);
    std::swap(f, f_next);
  }
  if (want_idle) IdleMarginals(L, f, g.layer(K), out);
  return out;
}

// ---------------------------------------------------------------------------
// ComputeJpdaMarginals helpers.

absl::Status Validate(const JpdaProblem& problem, const JpdaOptions& options) {
  if (problem.weight.rows() != problem.miss.size()) {
    return absl::InvalidArgumentError(absl::StrCat("JPDA problem: weight has ", problem.weight.rows(),
                                                   " rows (tracks) but miss has ", problem.miss.size(),
                                                   " entries"));
  }
  for (Eigen::Index i = 0; i < problem.weight.rows(); ++i) {
    for (Eigen::Index j = 0; j < problem.weight.cols(); ++j) {
      const double w = problem.weight(i, j);
      if (!std::isfinite(w) || w < 0.0) {
        return absl::InvalidArgumentError(
            absl::StrCat("JPDA problem: weight(", i, ", ", j, ") = ", w, " must be finite and >= 0"));
      }
    }
    const double q = problem.miss(i);
    if (!std::isfinite(q) || q <= 0.0) {
      return absl::InvalidArgumentError(
          absl::StrCat("JPDA problem: miss(", i, ") = ", q, " must be finite and > 0"));
    }
  }
  if (options.max_exact_side < 1 || options.max_exact_side > kMaxExactSide) {
    return absl::InvalidArgumentError(absl::StrCat("JPDA options: max_exact_side = ", options.max_exact_side,
                                                   " must be in [1, ", kMaxExactSide, "]"));
  }
  return absl::OkStatus();
}

// Solves tracks x measurements of `weight` / `miss` exactly and writes the
// result to the rows and columns of `out` named by track_to and meas_to
// (indexed like `tracks` and `measurements`).
void SolveExactlyInto(const Eigen::MatrixXd& weight, const Eigen::VectorXd& miss,
                      const std::vector<int>& tracks, const std::vector<int>& measurements,
                      const std::vector<int>& track_to, const std::vector<int>& meas_to, JpdaMarginals* out) {
  const int nt = static_cast<int>(tracks.size()), nm = static_cast<int>(measurements.size());
  JpdaProblem sub;
  sub.weight.resize(nt, nm);
  sub.miss.resize(nt);
  for (int a = 0; a < nt; ++a) {
    sub.miss(a) = miss(tracks[a]);
    for (int b = 0; b < nm; ++b) sub.weight(a, b) = weight(tracks[a], measurements[b]);
  }
  const JpdaMarginals solved = ExactJpdaMarginals(sub);
  for (int a = 0; a < nt; ++a) {
    out->beta_miss(track_to[a]) = solved.beta_miss(a);
    for (int b = 0; b < nm; ++b) out->beta(track_to[a], meas_to[b]) = solved.beta(a, b);
  }
}

// A cluster too large to solve exactly: keeps the gated pairs in order of
// decreasing w' (ties by track, then measurement) whenever the piece they
// join stays within max_exact_side, drops the others, and solves the pieces
// exactly. Returns the error bound min(1, sum of w'/(1 + w') over the
// dropped pairs).
//
// Why that bounds the error of every entry. (1) A dropped pair e = (i, j) is
// used with probability P(e) <= w'_e / (1 + w'_e): removing e from each
// event that uses it maps those events one-to-one onto events that use
// neither e nor i nor j, multiplying each weight by 1 / w'_e, so P(e) / w'_e
// <= P(not e) = 1 - P(e). (2) The pieces' solution is the exact distribution
// conditioned on A = "no dropped pair used" (without the dropped pairs the
// weight factorises over the pieces), and for any event B,
// |P(B | A) - P(B)| = |P(B | A) P(not A) - P(B and not A)| <= P(not A)
// <= sum_e P(e).
double ApproximateInto(const Eigen::MatrixXd& weight, const Eigen::VectorXd& miss,
                       const AssociationCluster& cluster, int max_exact_side, JpdaMarginals* out) {
  const int nt = static_cast<int>(cluster.tracks.size()), nm = static_cast<int>(cluster.measurements.size());
  struct Pair {
    int a, b;          // local track and measurement
    double log_ratio;  // ln w'
  };
  std::vector<Pair> pairs;
  Eigen::MatrixXd local(nt, nm);
  Eigen::VectorXd local_miss(nt);
  for (int a = 0; a < nt; ++a) {
    const int i = cluster.tracks[a];
    local_miss(a) = miss(i);
    for (int b = 0; b < nm; ++b) {
      const double w = weight(i, cluster.measurements[b]);
      local(a, b) = w;
      if (w > 0.0) pairs.push_back({a, b, std::log(w) - std::log(miss(i))});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    if (x.log_ratio != y.log_ratio) return x.log_ratio > y.log_ratio;
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });

  Components components(nt, nm);
  double dropped = 0.0;
  for (const Pair& p : pairs) {
    const int ra = components.Find(components.TrackNode(p.a));
    const int rb = components.Find(components.MeasurementNode(p.b));
    if (ra == rb) continue;
    if (components.MergedSmallerSide(ra, rb) <= max_exact_side) {
      components.Union(ra, rb);
      continue;
    }
    local(p.a, p.b) = 0.0;
    dropped += 1.0 / (1.0 + std::exp(-p.log_ratio));  // w' / (1 + w'), stable
  }

  for (const AssociationCluster& piece : SplitIntoClusters(local)) {
    std::vector<int> track_to(piece.tracks.size()), meas_to(piece.measurements.size());
    for (std::size_t a = 0; a < piece.tracks.size(); ++a) track_to[a] = cluster.tracks[piece.tracks[a]];
    for (std::size_t b = 0; b < piece.measurements.size(); ++b) {
      meas_to[b] = cluster.measurements[piece.measurements[b]];
    }
    SolveExactlyInto(local, local_miss, piece.tracks, piece.measurements, track_to, meas_to, out);
  }
  return std::min(1.0, dropped);
}

}  // namespace

std::vector<AssociationCluster> SplitIntoClusters(const Eigen::MatrixXd& weight) {
  const int n = static_cast<int>(weight.rows()), m = static_cast<int>(weight.cols());
  Components components(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (!(weight(i, j) > 0.0)) continue;
      const int a = components.Find(components.TrackNode(i)),
                b = components.Find(components.MeasurementNode(j));
      if (a != b) components.Union(a, b);
    }
  }
  // Roots are the smallest node of their component and tracks come first, so
  // a cluster's root is its smallest track: numbering roots in track order
  // orders the clusters by smallest track.
  std::vector<AssociationCluster> clusters;
  std::vector<int> cluster_of_root(n + m, -1);
  for (int i = 0; i < n; ++i) {
    const int r = components.Find(components.TrackNode(i));
    if (cluster_of_root[r] < 0) {
      cluster_of_root[r] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[cluster_of_root[r]].tracks.push_back(i);
  }
  for (int j = 0; j < m; ++j) {
    const int r = components.Find(components.MeasurementNode(j));
    if (cluster_of_root[r] >= 0) clusters[cluster_of_root[r]].measurements.push_back(j);
  }
  return clusters;
}

JpdaMarginals EnumerateJpdaMarginals(const JpdaProblem& problem) {
  const int n = static_cast<int>(problem.weight.rows()), m = static_cast<int>(problem.weight.cols());
  JpdaMarginals result;
  result.beta = Eigen::MatrixXd::Zero(n, m);
  result.beta_miss = Eigen::VectorXd::Zero(n);

  // Depth-first over tracks: each takes no measurement or a free gated one.
  // Two passes: the first finds the largest event weight's exponent, the
  // second adds every event scaled by it, so nothing overflows.
  std::vector<int> choice(n, -1);
  std::vector<char> used(m, 0);
  int top_exponent = std::numeric_limits<int>::min();
  bool accumulate = false;
  double total = 0.0;
  auto visit = [&](auto&& self, int i, SplitDouble w) -> void {
    if (i == n) {
      if (!accumulate) {
        top_exponent = std::max(top_exponent, w.exponent);
        return;
      }
      const double p = std::ldexp(w.mantissa, w.exponent - top_exponent);
      total += p;
      for (int t = 0; t < n; ++t) {
        if (choice[t] < 0) {
          result.beta_miss(t) += p;
        } else {
          result.beta(t, choice[t]) += p;
        }
      }
      return;
    }
    choice[i] = -1;
    self(self, i + 1, Times(w, Split(problem.miss(i))));
    for (int j = 0; j < m; ++j) {
      if (used[j] || !(problem.weight(i, j) > 0.0)) continue;
      used[j] = 1;
      choice[i] = j;
      self(self, i + 1, Times(w, Split(problem.weight(i, j))));
      used[j] = 0;
    }
    choice[i] = -1;
  };
  visit(visit, 0, SplitDouble{});
  accumulate = true;
  visit(visit, 0, SplitDouble{});
  result.beta /= total;
  result.beta_miss /= total;
  return result;
}

JpdaMarginals ExactJpdaMarginals(const JpdaProblem& problem) {
  const int n = static_cast<int>(problem.weight.rows()), m = static_cast<int>(problem.weight.cols());
  if (std::min(n, m) > kMaxExactSide) {
    std::fprintf(stderr, "ExactJpdaMarginals: min(%d tracks, %d measurements) exceeds kMaxExactSide = %d\n",
                 n, m, kMaxExactSide);
    std::abort();
  }
  JpdaMarginals result;
  result.beta = Eigen::MatrixXd::Zero(n, m);
  result.beta_miss = Eigen::VectorXd::Ones(n);
  if (n == 0 || m == 0) return result;

  // The smaller side is the memo key; with tracks outside, rows come out
  // directly, otherwise columns do and beta_miss comes from the inner side.
  const bool outer_is_tracks = m <= n;
  const Layers layers = MakeLayers(problem, outer_is_tracks);
  const LayerProbabilities p = SolveLayers(layers, /*want_idle=*/!outer_is_tracks);
  const int s = layers.inner;
  for (int k = 0; k < layers.outer; ++k) {
    const int outer = layers.outer_index[k];
    if (outer_is_tracks) result.beta_miss(outer) = p.none[k];
    for (int l = 0; l < s; ++l) {
      const double q = p.take[static_cast<std::size_t>(k) * s + l];
      const int inner = layers.inner_index[l];
      if (outer_is_tracks) {
        result.beta(outer, inner) = q;
      } else {
        result.beta(inner, outer) = q;
      }
    }
  }
  if (!outer_is_tracks) {
    for (int l = 0; l < s; ++l) result.beta_miss(layers.inner_index[l]) = p.idle[l];
  }
  return result;
}

absl::StatusOr<JpdaMarginals> ComputeJpdaMarginals(const JpdaProblem& problem, const JpdaOptions& options) {
  if (absl::Status status = Validate(problem, options); !status.ok()) return status;
  const int n = static_cast<int>(problem.weight.rows()), m = static_cast<int>(problem.weight.cols());
  JpdaMarginals result;
  result.beta = Eigen::MatrixXd::Zero(n, m);
  result.beta_miss = Eigen::VectorXd::Ones(n);  // tracks without a gated measurement

  const std::vector<AssociationCluster> clusters = SplitIntoClusters(problem.weight);
  result.clusters = static_cast<int>(clusters.size());
  for (const AssociationCluster& cluster : clusters) {
    const int nt = static_cast<int>(cluster.tracks.size()),
              nm = static_cast<int>(cluster.measurements.size());
    if (nt + nm > result.largest_cluster_tracks + result.largest_cluster_measurements) {
      result.largest_cluster_tracks = nt;
      result.largest_cluster_measurements = nm;
    }
    if (nm == 0) continue;  // beta_miss = 1 already
    if (std::min(nt, nm) <= options.max_exact_side) {
      SolveExactlyInto(problem.weight, problem.miss, cluster.tracks, cluster.measurements, cluster.tracks,
                       cluster.measurements, &result);
      continue;
    }
    ++result.approximated_clusters;
    result.error_bound = std::max(result.error_bound, ApproximateInto(problem.weight, problem.miss, cluster,
                                                                      options.max_exact_side, &result));
  }
  return result;
}

}  // namespace uavtrack::assign
