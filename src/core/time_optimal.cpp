#include "cellplan/time_optimal.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "cellplan/polynomial.h"

namespace cellplan {

const char* to_string(LimitKind kind) {
  switch (kind) {
    case LimitKind::kNone: return "none";
    case LimitKind::kVelocity: return "velocity";
    case LimitKind::kAcceleration: return "acceleration";
    case LimitKind::kDriveMoment: return "drive_moment";
    case LimitKind::kJerk: return "jerk";
  }
  return "?";
}

const char* to_string(ToppFailure failure) {
  switch (failure) {
    case ToppFailure::kNone: return "none";
    case ToppFailure::kHoldingTorque: return "holding_torque";
    case ToppFailure::kNoAdmissibleMotion: return "no_admissible_motion";
    case ToppFailure::kTorqueUncertified: return "torque_uncertified";
    case ToppFailure::kJerkUncertified: return "jerk_uncertified";
    case ToppFailure::kPeriodRounding: return "period_rounding";
  }
  return "?";
}

double kinematic_lower_bound(const std::vector<Eigen::VectorXd>& q, const PathLimits& limits) {
  if (q.size() < 2) return 0.0;
  const Eigen::VectorXd& v = limits.velocity;
  double sum = 0.0;
  Eigen::VectorXd travel = Eigen::VectorXd::Zero(v.size());
  for (std::size_t k = 1; k < q.size(); ++k) {
    const Eigen::VectorXd d = (q[k] - q[k - 1]).cwiseAbs();
    sum += d.cwiseQuotient(v).maxCoeff();
    travel += d;
  }
  double bound = sum;
  if (limits.acceleration) {
    // |q̇| is Lipschitz with constant a_max and at most v_max: rest to rest, the largest
    // travel in time T is the trapezoid's.
    for (int a = 0; a < v.size(); ++a) {
      const double D = travel[a], vm = v[a], am = (*limits.acceleration)[a];
      const double t = D >= vm * vm / am ? D / vm + vm / am : 2 * std::sqrt(D / am);
      bound = std::max(bound, t);
    }
  }
  return bound;
}

namespace {

constexpr double kMaxPhaseVelocitySquared = 1e6;  // x = ṡ² cap where q' = 0 on all joints

struct Constraint {
  double alpha, beta, gamma;  // α u + β x ≤ γ
  LimitKind kind;
  int joint;
};

struct Vec2 {
  double u, x;
};

/// A convex polygon in the (u, x) plane, clipped by half-planes (Sutherland–Hodgman on
/// two buffers).
struct Polygon {
  static constexpr int kMax = 256;
  std::array<Vec2, kMax> buf[2];
  int which = 0, count = 0;

  void reset(std::initializer_list<Vec2> vertices) {
    which = 0;
    count = 0;
    for (const Vec2& p : vertices) buf[0][static_cast<std::size_t>(count++)] = p;
  }
  /// Keeps the part where α u + β x ≤ γ. A vertex within rounding of the line counts as
  /// on it, so that a polygon cut down to a segment (the band of a single x) survives.
  void clip(double alpha, double beta, double gamma) {
    if (count == 0) return;
    const std::array<Vec2, kMax>& in = buf[which];
    auto side = [&](const Vec2& P) {
      const double a = alpha * P.u, b = beta * P.x;
      const double d = a + b - gamma;
      return std::abs(d) <= 1e-12 * (std::abs(a) + std::abs(b) + std::abs(gamma)) ? 0.0 : d;
    };
    bool inside = true;
    for (int i = 0; i < count && inside; ++i) inside = side(in[static_cast<std::size_t>(i)]) <= 0;
    if (inside) return;
    std::array<Vec2, kMax>& out = buf[1 - which];
    int m = 0;
    const double d0 = side(in[0]);
    double dP = d0;
    for (int i = 0; i < count; ++i) {
      const Vec2& P = in[static_cast<std::size_t>(i)];
      const bool last = i + 1 == count;
      const Vec2& Q = in[static_cast<std::size_t>(last ? 0 : i + 1)];
      const double dQ = last ? d0 : side(Q);
      if (dP <= 0) out[static_cast<std::size_t>(m++)] = P;
      if ((dP < 0 && dQ > 0) || (dP > 0 && dQ < 0)) {
        const double f = dP / (dP - dQ);
        out[static_cast<std::size_t>(m++)] = {P.u + f * (Q.u - P.u), P.x + f * (Q.x - P.x)};
      }
      if (m >= kMax - 2) break;  // cannot happen for convex input; guards the buffer
      dP = dQ;
    }
    which = 1 - which;
    count = m;
  }
  bool x_range(double& lo, double& hi) const {
    if (count == 0) return false;
    lo = HUGE_VAL;
    hi = -HUGE_VAL;
    for (int i = 0; i < count; ++i) {
      lo = std::min(lo, buf[which][static_cast<std::size_t>(i)].x);
      hi = std::max(hi, buf[which][static_cast<std::size_t>(i)].x);
    }
    return true;
  }
};

/// max c·z over z = (u, x) in the box [u0, u1] × [x0, x1] subject to α_k u + β_k x ≤ γ_k for
/// the constraints of two lists (first, then second): incremental two-variable LP
/// (Seidel's, in the given order). A constraint the current optimum satisfies costs one
/// dot product; one it violates moves the optimum onto its line, found by a one-variable
/// LP over the constraints before it. Ties in c·z go to the larger u, so the optimum is
/// unique and the result deterministic.
bool lp2_max(const Constraint* first, int n_first, const Constraint* second, int n_second, double cu, double cx, double u0,
             double u1, double x0, double x1, Vec2& z) {
  z.u = cu >= 0 ? u1 : u0;
  z.x = cx >= 0 ? x1 : x0;
  const int total = n_first + n_second;
  auto at = [&](int k) -> const Constraint& { return k < n_first ? first[k] : second[k - n_first]; };
  for (int k = 0; k < total; ++k) {
    const Constraint& c = at(k);
    const double a = c.alpha, b = c.beta, g = c.gamma;
    const double au = a * z.u, bx = b * z.x;
    if (au + bx <= g || au + bx - g <= 1e-12 * (std::abs(au) + std::abs(bx) + std::abs(g))) continue;
    // The optimum lies on a u + b x = g: z = p + t d.
    const double nn = a * a + b * b;
    if (nn == 0) return false;  // 0 ≤ γ < 0: infeasible
    const Vec2 P{a * g / nn, b * g / nn};
    const Vec2 d{-b, a};
    double t_lo = -HUGE_VAL, t_hi = HUGE_VAL;
    auto bound = [&](double ad, double rhs) {  // ad·t ≤ rhs
      if (std::abs(ad) <= 1e-15 * (std::abs(rhs) + 1e-300)) return rhs >= -1e-12 * (1 + std::abs(rhs));
      if (ad > 0) t_hi = std::min(t_hi, rhs / ad);
      else t_lo = std::max(t_lo, rhs / ad);
      return true;
    };
    bool ok = bound(d.u, u1 - P.u) && bound(-d.u, P.u - u0) && bound(d.x, x1 - P.x) && bound(-d.x, P.x - x0);
    for (int j = 0; ok && j < k; ++j) {
      const Constraint& e = at(j);
      ok = bound(e.alpha * d.u + e.beta * d.x, e.gamma - (e.alpha * P.u + e.beta * P.x));
    }
    if (!ok || t_lo > t_hi + 1e-12 * (1 + std::abs(t_lo) + std::abs(t_hi))) return false;
    if (t_lo > t_hi) t_lo = t_hi = 0.5 * (t_lo + t_hi);
    const double slope = cu * d.u + cx * d.x;
    const double t = slope > 0 ? t_hi : slope < 0 ? t_lo : (d.u >= 0 ? t_hi : t_lo);
    z = {P.u + t * d.u, P.x + t * d.x};
  }
  return true;
}

/// Everything about the path on the grid that does not depend on the timing.
struct Grid {
  int n = 0, N = 0;
  std::vector<double> s;        // N + 1 grid points
  std::vector<double> delta;    // N intervals
  std::vector<int> piece;       // path piece of each interval
  std::vector<int> knot_index;  // grid index of each path knot
  // Per interval and joint (index i·n + a): q', q'' at the left end, 3·c3 (so that
  // q'(s_i + r) = p0 + p1 r + p2 r²), and q', q'' at the right end.
  std::vector<double> p0, p1, p2, dq_right, ddq_right;
  std::vector<double> dq_point;  // per grid point and joint: q'(s_j)
  bool torque = false;
  std::vector<Interval> ta, tb, tg;  // per interval and joint: enclosures of a, b, g
  std::vector<int> depth;            // per interval: own enclosures over 2^depth sub-boxes; −1: its block's
  std::vector<std::uint32_t> torque_active;  // per interval: bit a set: joint a's drive-moment constraints are in the LP
  std::vector<double> torque_limit;  // per joint: M_max·r (joint side), +inf for none
};

/// The range of a cubic's derivative `d` over [u0, u1] (exact).
void cubic_range(const double* c, double u0, double u1, int d, double& lo, double& hi) {
  double p[4] = {c[0], c[1], c[2], c[3]};
  // Shift to the sub-interval: p(u0 + r).
  double shifted[4];
  shifted[0] = p[0] + u0 * (p[1] + u0 * (p[2] + u0 * p[3]));
  shifted[1] = p[1] + u0 * (2 * p[2] + 3 * p[3] * u0);
  shifted[2] = p[2] + 3 * p[3] * u0;
  shifted[3] = p[3];
  polynomial_range(shifted, 4, u1 - u0, d, lo, hi);
}

/// Enclosures of a(s), b(s), g(s) per joint for every s in [s0, s1] of path piece k: the
/// hull of the ball-RNEA enclosures over `parts` equal sub-boxes (each box the exact ranges
/// of q, q', q'' there). More parts are tighter: the overestimate shrinks with the box.
void enclose_range(const JointPath& path, const PathLimits& lim, int k, double s0, double s1, int parts, Interval* A,
                   Interval* B, Interval* G) {
  const int n = path.dof;
  const double sk = path.s[static_cast<std::size_t>(k)];
  std::vector<Interval> qb(static_cast<std::size_t>(n)), dqb(qb.size()), ddqb(qb.size());
  for (int part = 0; part < parts; ++part) {
    const double u0 = s0 - sk + (s1 - s0) * part / parts;
    const double u1 = part + 1 == parts ? s1 - sk : s0 - sk + (s1 - s0) * (part + 1) / parts;
    for (int a = 0; a < n; ++a) {
      const double* c = path.coeffs(k, a);
      const auto aa = static_cast<std::size_t>(a);
      cubic_range(c, u0, u1, 0, qb[aa].lo, qb[aa].hi);
      cubic_range(c, u0, u1, 1, dqb[aa].lo, dqb[aa].hi);
      cubic_range(c, u0, u1, 2, ddqb[aa].lo, ddqb[aa].hi);
    }
    const PathDynamicsBounds b = path_dynamics_bounds(*lim.model, *lim.group, qb, dqb, ddqb, lim.gravity);
    for (int a = 0; a < n; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      auto hull = [&](Interval& into, const Interval& x) {
        into = part == 0 ? x : Interval{std::min(into.lo, x.lo), std::max(into.hi, x.hi)};
      };
      hull(A[a], b.a[aa]);
      hull(B[a], b.b[aa]);
      hull(G[a], b.g[aa]);
    }
  }
}

/// Grid interval i's own enclosures over 2^depth sub-boxes, intersected with the ones it
/// had (both hold, so their intersection does): refining never loosens a bound, and the
/// lazy constraint loop converges.
void enclose_interval(const JointPath& path, const PathLimits& lim, Grid& g, int i, int depth) {
  const auto ii = static_cast<std::size_t>(i);
  const int n = g.n;
  const auto e = ii * static_cast<std::size_t>(n);
  std::vector<Interval> A(static_cast<std::size_t>(n)), B(A.size()), G(A.size());
  enclose_range(path, lim, g.piece[ii], g.s[ii], g.s[ii + 1], 1 << depth, A.data(), B.data(), G.data());
  auto meet = [](Interval& into, const Interval& x) {
    const Interval m{std::max(into.lo, x.lo), std::min(into.hi, x.hi)};
    if (m.lo <= m.hi) into = m;  // (empty only by rounding: keep the old one)
  };
  for (int a = 0; a < n; ++a) {
    meet(g.ta[e + static_cast<std::size_t>(a)], A[static_cast<std::size_t>(a)]);
    meet(g.tb[e + static_cast<std::size_t>(a)], B[static_cast<std::size_t>(a)]);
    meet(g.tg[e + static_cast<std::size_t>(a)], G[static_cast<std::size_t>(a)]);
  }
  g.depth[ii] = depth;
}

Grid make_grid(const JointPath& path, const PathLimits& lim, int intervals) {
  Grid g;
  g.n = path.dof;
  const int K = path.num_pieces();
  const double S = path.length();
  g.s.push_back(0.0);
  g.knot_index.push_back(0);
  for (int k = 0; k < K; ++k) {
    const double s0 = path.s[static_cast<std::size_t>(k)], s1 = path.s[static_cast<std::size_t>(k + 1)];
    const int m = std::max(2, static_cast<int>(std::ceil(intervals * (s1 - s0) / S - 1e-9)));
    for (int i = 1; i <= m; ++i) {
      g.s.push_back(i == m ? s1 : s0 + (s1 - s0) * i / m);
      g.piece.push_back(k);
    }
    g.knot_index.push_back(static_cast<int>(g.s.size()) - 1);
  }
  g.N = static_cast<int>(g.piece.size());
  const int n = g.n, N = g.N;
  g.delta.resize(static_cast<std::size_t>(N));
  g.p0.resize(static_cast<std::size_t>(N * n));
  g.p1.resize(g.p0.size());
  g.p2.resize(g.p0.size());
  g.dq_right.resize(g.p0.size());
  g.ddq_right.resize(g.p0.size());
  g.dq_point.resize(static_cast<std::size_t>((N + 1) * n));
  for (int i = 0; i < N; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const int k = g.piece[ii];
    const double sk = path.s[static_cast<std::size_t>(k)];
    const double u0 = g.s[ii] - sk, u1 = g.s[ii + 1] - sk;
    g.delta[ii] = g.s[ii + 1] - g.s[ii];
    for (int a = 0; a < n; ++a) {
      const double* c = path.coeffs(k, a);
      const auto e = ii * static_cast<std::size_t>(n) + static_cast<std::size_t>(a);
      g.p0[e] = c[1] + u0 * (2 * c[2] + 3 * c[3] * u0);
      g.p1[e] = 2 * c[2] + 6 * c[3] * u0;
      g.p2[e] = 3 * c[3];
      g.dq_right[e] = c[1] + u1 * (2 * c[2] + 3 * c[3] * u1);
      g.ddq_right[e] = 2 * c[2] + 6 * c[3] * u1;
      g.dq_point[e] = g.p0[e];
      if (i == N - 1) g.dq_point[static_cast<std::size_t>(N * n + a)] = g.dq_right[e];
    }
  }
  if (lim.drive_moment && lim.model && lim.group) {
    g.torque_limit.resize(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) {
      const double r = lim.gear_ratios.size() == n ? lim.gear_ratios[a] : 1.0;
      g.torque_limit[static_cast<std::size_t>(a)] = (*lim.drive_moment)[a] * r;
      g.torque = g.torque || std::isfinite((*lim.drive_moment)[a]);
    }
  }
  if (g.torque) {
    g.ta.resize(static_cast<std::size_t>(N * n));
    g.tb.resize(g.ta.size());
    g.tg.resize(g.ta.size());
    // Coarse first: one enclosure per block of up to 8 intervals of a piece (depth −1),
    // refined to the interval's own where a drive moment comes close to its limit.
    g.depth.assign(static_cast<std::size_t>(N), -1);
    g.torque_active.assign(static_cast<std::size_t>(N), 0);
    constexpr int kBlock = 8;
    for (int i = 0; i < N;) {
      int j = i;
      while (j + 1 < N && j + 1 - i < kBlock && g.piece[static_cast<std::size_t>(j + 1)] == g.piece[static_cast<std::size_t>(i)]) ++j;
      const auto e = static_cast<std::size_t>(i * n);
      enclose_range(path, lim, g.piece[static_cast<std::size_t>(i)], g.s[static_cast<std::size_t>(i)], g.s[static_cast<std::size_t>(j + 1)], 1,
                    &g.ta[e], &g.tb[e], &g.tg[e]);
      for (int m = i + 1; m <= j; ++m) {
        for (int a = 0; a < n; ++a) {
          const auto to = static_cast<std::size_t>(m * n + a), from = e + static_cast<std::size_t>(a);
          g.ta[to] = g.ta[from];
          g.tb[to] = g.tb[from];
          g.tg[to] = g.tg[from];
        }
      }
      i = j + 1;
    }
  }
  return g;
}

/// The limits in force, with the local tightening of repairs.
struct Scales {
  std::vector<double> velocity;      // per grid point
  std::vector<double> acceleration;  // per interval
  std::vector<double> torque;        // per interval
};

struct Profile {
  std::vector<double> x;   // N + 1
  std::vector<double> u;   // N
  std::vector<double> dt;  // N
  std::vector<double> K_lo, K_hi, V;
  std::vector<ActiveLimit> binding;  // per interval (s and t filled later)
  bool ok = true;
  int failed_interval = -1;
  std::string message;
};

class Solver {
 public:
  Solver(const Grid& g, const PathLimits& lim, bool rest) : g_(g), lim_(lim), rest_(rest) {}

  /// x ≤ V_j at grid point j from the velocity limits.
  double velocity_bound(int j, const Scales& sc) const {
    double V = kMaxPhaseVelocitySquared;
    for (int a = 0; a < g_.n; ++a) {
      const double d = std::abs(g_.dq_point[static_cast<std::size_t>(j * g_.n + a)]);
      const double v = lim_.velocity[a] * sc.velocity[static_cast<std::size_t>(j)];
      if (d * std::sqrt(kMaxPhaseVelocitySquared) > v) V = std::min(V, v * v / (d * d));
    }
    return V;
  }
  int velocity_joint(int j) const {
    int best = -1;
    double V = HUGE_VAL;
    for (int a = 0; a < g_.n; ++a) {
      const double d = std::abs(g_.dq_point[static_cast<std::size_t>(j * g_.n + a)]);
      if (d == 0) continue;
      const double Va = lim_.velocity[a] * lim_.velocity[a] / (d * d);
      if (Va < V) {
        V = Va;
        best = a;
      }
    }
    return best;
  }

  /// The constraints of stage i on (u, x = x_i), x_{i+1} = x + 2Δu, each sufficient for
  /// its limit on the whole interval, not only at its ends: a polynomial on [0, Δ] lies
  /// within the hull of its Bernstein coefficients, and these are linear in (u, x).
  /// x_max bounds x on the interval (max of V_i, V_{i+1}): velocity constraints it already
  /// implies are left out.
  void stage_constraints(int i, const Scales& sc, double x_max, std::vector<Constraint>& out) const {
    const int n = g_.n;
    const auto ii = static_cast<std::size_t>(i);
    const double D = g_.delta[ii], D2 = 2 * D;
    const double v_scale = std::min(sc.velocity[ii], sc.velocity[ii + 1]);
    for (int a = 0; a < n; ++a) {
      const auto e = ii * static_cast<std::size_t>(n) + static_cast<std::size_t>(a);
      const double p0 = g_.p0[e], p1 = g_.p1[e], p2 = g_.p2[e];
      // q̇² = q'(r)² x(r): Bernstein coefficients of q' (degree 2), of q'² (4), then of
      // the product with x(r) = x (1 − τ) + x_{i+1} τ (degree 5).
      const double b0 = p0, b1 = p0 + 0.5 * p1 * D, b2 = p0 + p1 * D + p2 * D * D;
      const double pi[5] = {b0 * b0, b0 * b1, (2 * b0 * b2 + 4 * b1 * b1) / 6, b1 * b2, b2 * b2};
      const double v = lim_.velocity[a] * v_scale, v2 = v * v;
      // Every b_j ≤ max π · max(x_i, x_{i+1}): nothing to add when that is within v².
      const double pi_max = std::max({pi[0], pi[1], pi[2], pi[3], pi[4]});
      for (int j = 1; j <= 5 && pi_max * x_max > v2 * (1 - 1e-12); ++j) {  // j = 0 is x ≤ V_i, the polygon's own bound
        const double left = j < 5 ? (5 - j) * pi[j] / 5 : 0.0, right = j * pi[j - 1] / 5;
        if (left <= 0 && right <= 0) continue;
        out.push_back({right * D2, left + right, v2, LimitKind::kVelocity, a});
      }
      if (lim_.acceleration) {
        // q̈(r) = e0 + e1 r + e2 r², e0 = p0 u + p1 x, e1 = 3 p1 u + 2 p2 x, e2 = 5 p2 u;
        // its Bernstein coefficients: q̈(0), q̈(0) + e1 Δ/2, q̈(Δ).
        const double A = (*lim_.acceleration)[a] * sc.acceleration[ii];
        const double al[3] = {p0, p0 + 1.5 * p1 * D, p0 + 3 * p1 * D + 5 * p2 * D * D};
        const double be[3] = {p1, p1 + p2 * D, p1 + 2 * p2 * D};
        for (int j = 0; j < 3; ++j) {
          out.push_back({al[j], be[j], A, LimitKind::kAcceleration, a});
          out.push_back({-al[j], -be[j], A, LimitKind::kAcceleration, a});
        }
      }
    }
    if (g_.torque && g_.torque_active[ii]) {
      for (int a = 0; a < n; ++a) {
        const double T = g_.torque_limit[static_cast<std::size_t>(a)];
        if (!std::isfinite(T) || !(g_.torque_active[ii] >> a & 1u)) continue;
        const auto e = ii * static_cast<std::size_t>(n) + static_cast<std::size_t>(a);
        const Interval A = g_.ta[e], B = g_.tb[e], G = g_.tg[e];
        // τ(s) ∈ [A] u + [B] x(s) + [G] for every s of the interval; x(s) ≥ 0 runs
        // between x and x + 2Δu, so the extremes are at the ends. A repair scales the
        // headroom the motion may use above the static torque, never the static part.
        const double up = (T - G.hi) * (T - G.hi > 0 ? sc.torque[ii] : 1.0);
        const double down = (T + G.lo) * (T + G.lo > 0 ? sc.torque[ii] : 1.0);
        for (double Au : {A.lo, A.hi}) {
          out.push_back({Au, B.hi, up, LimitKind::kDriveMoment, a});
          out.push_back({Au + D2 * B.hi, B.hi, up, LimitKind::kDriveMoment, a});
          out.push_back({-Au, -B.lo, down, LimitKind::kDriveMoment, a});
          out.push_back({-Au - D2 * B.lo, -B.lo, down, LimitKind::kDriveMoment, a});
        }
      }
    }
  }

  /// The maximum velocity curve: per grid point the largest x that some admissible u
  /// allows there (for plots; the solve does not need it).
  std::vector<double> maximum_velocity_curve(const Scales& sc) const {
    std::vector<double> out(static_cast<std::size_t>(g_.N + 1), 0.0);
    std::vector<Constraint> cs;
    for (int i = 0; i <= g_.N; ++i) {
      const double V = velocity_bound(i, sc);
      if (i == g_.N) {
        out[static_cast<std::size_t>(i)] = V;
        break;
      }
      const double Vn = velocity_bound(i + 1, sc), D2 = 2 * g_.delta[static_cast<std::size_t>(i)];
      cs.clear();
      stage_constraints(i, sc, std::max(V, Vn), cs);
      Vec2 top;
      out[static_cast<std::size_t>(i)] =
          lp2_max(cs.data(), static_cast<int>(cs.size()), nullptr, 0, 0.0, 1.0, -V / D2 - 1.0, Vn / D2 + 1.0, 0.0, V, top) ? top.x : 0.0;
    }
    return out;
  }

  Profile solve(const Scales& sc) const {
    const int N = g_.N;
    Profile p;
    p.K_lo.assign(static_cast<std::size_t>(N + 1), 0.0);
    p.K_hi.assign(static_cast<std::size_t>(N + 1), 0.0);
    p.V.resize(static_cast<std::size_t>(N + 1));
    for (int j = 0; j <= N; ++j) p.V[static_cast<std::size_t>(j)] = velocity_bound(j, sc);
    p.K_hi[static_cast<std::size_t>(N)] = rest_ ? 0.0 : p.V[static_cast<std::size_t>(N)];
    // Every stage's constraints once, flat.
    thread_local std::vector<Constraint> all;
    thread_local std::vector<std::size_t> begin;
    all.clear();
    begin.assign(static_cast<std::size_t>(N + 1), 0);
    for (int i = 0; i < N; ++i) {
      begin[static_cast<std::size_t>(i)] = all.size();
      stage_constraints(i, sc, std::max(p.V[static_cast<std::size_t>(i)], p.V[static_cast<std::size_t>(i + 1)]), all);
    }
    begin[static_cast<std::size_t>(N)] = all.size();
    auto stage = [&](int i) {
      return std::make_pair(all.data() + begin[static_cast<std::size_t>(i)], all.data() + begin[static_cast<std::size_t>(i + 1)]);
    };
    // Backward: the controllable sets. In (u, x), the band lo ≤ x + 2Δu ≤ hi that reaches
    // K_{i+1} comes first, then the stage's own constraints.
    for (int i = N - 1; i >= 0; --i) {
      const auto ii = static_cast<std::size_t>(i);
      const auto [cb, ce] = stage(i);
      const int m = static_cast<int>(ce - cb);
      const double D2 = 2 * g_.delta[ii], V = p.V[ii];
      const double lo = p.K_lo[ii + 1], hi = p.K_hi[ii + 1];
      const Constraint band[2] = {{D2, 1.0, hi, LimitKind::kNone, -1}, {-D2, -1.0, -lo, LimitKind::kNone, -1}};
      const double u0 = -V / D2 - 1.0, u1 = p.V[ii + 1] / D2 + 1.0;
      Vec2 top;
      if (!lp2_max(band, 2, cb, m, 0.0, 1.0, u0, u1, 0.0, V, top)) {
        p.ok = false;
        p.failed_interval = i;
        return p;
      }
      // The lower end is 0 unless standing still there is not controllable (the usual case
      // costs one pass: some u with lo ≤ 2Δu ≤ hi and α u ≤ γ at x = 0).
      double ulo = lo / D2, uhi = hi / D2;
      for (const Constraint* c = cb; c != ce; ++c) {
        if (c->alpha > 0) uhi = std::min(uhi, c->gamma / c->alpha);
        else if (c->alpha < 0) ulo = std::max(ulo, c->gamma / c->alpha);
        else if (c->gamma < 0) ulo = HUGE_VAL;
      }
      double x_lo = 0.0;
      if (ulo > uhi) {
        Vec2 bottom;
        if (!lp2_max(band, 2, cb, m, 0.0, -1.0, u0, u1, 0.0, V, bottom)) {
          p.ok = false;
          p.failed_interval = i;
          return p;
        }
        x_lo = bottom.x;
      }
      p.K_lo[ii] = std::max(0.0, x_lo);
      p.K_hi[ii] = std::min(V, top.x);
      if (p.K_lo[ii] > p.K_hi[ii]) p.K_lo[ii] = p.K_hi[ii];
    }
    if (rest_ && p.K_lo[0] > 1e-12 * (1 + p.K_hi[0])) {
      p.ok = false;
      p.failed_interval = 0;
      return p;
    }
    // Forward: the largest s̈ that keeps the next state controllable.
    p.x.assign(static_cast<std::size_t>(N + 1), 0.0);
    p.u.assign(static_cast<std::size_t>(N), 0.0);
    p.dt.assign(static_cast<std::size_t>(N), 0.0);
    p.binding.assign(static_cast<std::size_t>(N), ActiveLimit{});
    p.x[0] = rest_ ? 0.0 : p.K_hi[0];
    for (int i = 0; i < N; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const auto [cb, ce] = stage(i);
      const double x = p.x[ii], D2 = 2 * g_.delta[ii];
      double u_lo = -HUGE_VAL, u_hi = HUGE_VAL;
      const Constraint* c_lo = nullptr;
      const Constraint* c_hi = nullptr;
      for (const Constraint* c = cb; c != ce; ++c) {
        if (c->alpha == 0) continue;
        const double b = (c->gamma - c->beta * x) / c->alpha;
        if (c->alpha > 0 && b < u_hi) {
          u_hi = b;
          c_hi = c;
        }
        if (c->alpha < 0 && b > u_lo) {
          u_lo = b;
          c_lo = c;
        }
      }
      const double band_lo = (p.K_lo[ii + 1] - x) / D2, band_hi = (p.K_hi[ii + 1] - x) / D2;
      double u = std::min(u_hi, band_hi);
      u = std::max(u, band_lo);
      p.u[ii] = u;
      double xn = std::clamp(x + D2 * u, p.K_lo[ii + 1], p.K_hi[ii + 1]);
      if (i == N - 1 && rest_) xn = 0.0;
      p.x[ii + 1] = std::max(0.0, xn);
      const double den = std::sqrt(p.x[ii]) + std::sqrt(p.x[ii + 1]);
      if (!(den > 0)) {
        p.ok = false;
        p.failed_interval = i;
        return p;
      }
      p.dt[ii] = 2 * g_.delta[ii] / den;
      // What is active: the velocity bound, the stage constraint that set u, or none
      // (u set by the controllable set: braking for a limit further on, which is
      // active there).
      ActiveLimit& act = p.binding[ii];
      const double scale_u = 1e-9 * (std::abs(u) + 1.0);
      if (std::abs(x - p.V[ii]) <= 1e-9 * p.V[ii] && p.V[ii] < kMaxPhaseVelocitySquared) {
        act.kind = LimitKind::kVelocity;
        act.joint = velocity_joint(i);
      } else if (c_hi && std::abs(u - u_hi) <= scale_u) {
        act.kind = c_hi->kind;
        act.joint = c_hi->joint;
      } else if (c_lo && std::abs(u - u_lo) <= scale_u) {
        act.kind = c_lo->kind;
        act.joint = c_lo->joint;
      }
    }
    return p;
  }

 private:
  const Grid& g_;
  const PathLimits& lim_;
  bool rest_;
};

/// Exact maxima of |q̇^a| / v^a and |q̈^a| / a^a on interval i of a profile (closed form:
/// q̈(r) is a quadratic in r = s − s_i, q̇² = q'(r)² x(r) a quintic whose interior
/// extrema are roots of q̈).
struct IntervalPeaks {
  double velocity = 0, acceleration = 0, jerk = 0;  // absolute, per joint
};
IntervalPeaks interval_peaks(const Grid& g, const Profile& p, int i, int a) {
  const auto e = static_cast<std::size_t>(i * g.n + a);
  const double x0 = p.x[static_cast<std::size_t>(i)], u = p.u[static_cast<std::size_t>(i)], D = g.delta[static_cast<std::size_t>(i)];
  const double p0 = g.p0[e], p1 = g.p1[e], p2 = g.p2[e];
  const double e0 = u * p0 + p1 * x0, e1 = 3 * u * p1 + 2 * p2 * x0, e2 = 5 * u * p2;
  auto acc = [&](double r) { return e0 + r * (e1 + r * e2); };
  auto vel2 = [&](double r) {
    const double d = p0 + r * (p1 + r * p2);
    return d * d * std::max(0.0, x0 + 2 * u * r);
  };
  IntervalPeaks pk;
  pk.acceleration = std::max(std::abs(acc(0)), std::abs(acc(D)));
  double v2 = std::max(vel2(0), vel2(D));
  if (e2 != 0) {
    const double r = -e1 / (2 * e2);
    if (r > 0 && r < D) pk.acceleration = std::max(pk.acceleration, std::abs(acc(r)));
    const double disc = e1 * e1 - 4 * e2 * e0;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double qq = -0.5 * (e1 + (e1 >= 0 ? sq : -sq));
      for (double root : {qq / e2, qq != 0 ? e0 / qq : 0.0}) {
        if (root > 0 && root < D) v2 = std::max(v2, vel2(root));
      }
    }
  } else if (e1 != 0) {
    const double root = -e0 / e1;
    if (root > 0 && root < D) v2 = std::max(v2, vel2(root));
  }
  pk.velocity = std::sqrt(v2);
  // Inside the interval q⃛ = (dq̈/ds) ṡ = (e1 + 2 e2 r) √x(r); its square is a cubic whose
  // interior extremum (other than q⃛ = 0) is at r = −(2 e2 x0 + u e1) / (6 u e2).
  auto jerk2 = [&](double r) {
    const double d = e1 + 2 * e2 * r;
    return d * d * std::max(0.0, x0 + 2 * u * r);
  };
  double j2 = std::max(jerk2(0), jerk2(D));
  if (u != 0 && e2 != 0) {
    const double r = -(2 * e2 * x0 + u * e1) / (6 * u * e2);
    if (r > 0 && r < D) j2 = std::max(j2, jerk2(r));
  }
  pk.jerk = std::sqrt(j2);
  return pk;
}

/// A rigorous enclosure of τ_a on interval i: ([A] u + [B] [x_i, x_{i+1}])·f + [G], f the
/// factor of a uniform slow-down (1/c²).
Interval interval_torque(const Grid& g, double u, double x0, double x1, int i, int a, double dynamic_factor = 1.0) {
  const auto e = static_cast<std::size_t>(i * g.n + a);
  const Interval A = g.ta[e], B = g.tb[e], G = g.tg[e];
  const double xl = std::min(x0, x1), xh = std::max(x0, x1);
  const double au0 = A.lo * u, au1 = A.hi * u;
  const double bx[4] = {B.lo * xl, B.lo * xh, B.hi * xl, B.hi * xh};
  const double dyn_lo = std::min(au0, au1) + *std::min_element(bx, bx + 4);
  const double dyn_hi = std::max(au0, au1) + *std::max_element(bx, bx + 4);
  return {dyn_lo * dynamic_factor + G.lo, dyn_hi * dynamic_factor + G.hi};
}

/// q(t) of a profile with constant s̈ per interval: cubic ∘ quadratic, degree 6.
Trajectory compose_constant_acceleration(const JointPath& path, const Grid& g, const Profile& p) {
  Trajectory tr;
  tr.dof = g.n;
  tr.order = 7;
  tr.t.assign(1, 0.0);
  tr.coefficients.assign(static_cast<std::size_t>(g.N * g.n * tr.order), 0.0);
  for (int i = 0; i < g.N; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    tr.t.push_back(tr.t.back() + p.dt[ii]);
    const int k = g.piece[ii];
    // σ(τ) = σ0 + v τ + w τ²; q(σ) = c0 + c1 σ + c2 σ² + c3 σ³, expanded in τ.
    const double s0 = g.s[ii] - path.s[static_cast<std::size_t>(k)], v = std::sqrt(p.x[ii]), w = 0.5 * p.u[ii];
    const double v2 = v * v, w2 = w * w;
    for (int a = 0; a < g.n; ++a) {
      const double* c = path.coeffs(k, a);
      // Shift the cubic to σ0 first: q(σ0 + y) = d0 + d1 y + d2 y² + d3 y³, y = v τ + w τ².
      const double d0 = c[0] + s0 * (c[1] + s0 * (c[2] + s0 * c[3]));
      const double d1 = c[1] + s0 * (2 * c[2] + 3 * c[3] * s0);
      const double d2 = c[2] + 3 * c[3] * s0, d3 = c[3];
      double* o = tr.coeffs(i, a);
      o[0] = d0;
      o[1] = d1 * v;
      o[2] = d1 * w + d2 * v2;
      o[3] = 2 * d2 * v * w + d3 * v2 * v;
      o[4] = d2 * w2 + 3 * d3 * v2 * w;
      o[5] = 3 * d3 * v * w2;
      o[6] = d3 * w2 * w;
    }
  }
  return tr;
}

/// The FIR-smoothed time law: s_f(t) = (1/w) ∫_{t−w}^{t} s(τ) dτ, s held at 0 before the
/// start and at S after the end. s_f starts and ends at rest with s̈_f = 0; its pieces
/// are cubics in t (s⃛_f = (s̈(t) − s̈(t − w)) / w is piecewise constant).
struct TimeLaw {
  std::vector<double> t;  // breakpoints, size pieces + 1
  std::vector<double> c;  // 4 per piece: s_f(t_j + τ) = Σ c_i τ^i
};

TimeLaw smooth_time_law(const Grid& g, const Profile& p, double w) {
  const int N = g.N;
  std::vector<double> t0(static_cast<std::size_t>(N + 1), 0.0);
  for (int i = 0; i < N; ++i) t0[static_cast<std::size_t>(i + 1)] = t0[static_cast<std::size_t>(i)] + p.dt[static_cast<std::size_t>(i)];
  const double T = t0.back(), S = g.s.back();
  // Prefix integral P(t) = ∫_0^t s: on piece i, P(t_i + τ) = P_i + s_i τ + √x_i τ²/2 + u_i τ³/6.
  std::vector<double> P(static_cast<std::size_t>(N + 1), 0.0);
  auto piece_poly = [&](int i, double* c) {
    const auto ii = static_cast<std::size_t>(i);
    c[0] = P[ii];
    c[1] = g.s[ii];
    c[2] = 0.5 * std::sqrt(p.x[ii]);
    c[3] = p.u[ii] / 6.0;
  };
  for (int i = 0; i < N; ++i) {
    double c[4];
    piece_poly(i, c);
    P[static_cast<std::size_t>(i + 1)] = polynomial_value(c, 4, p.dt[static_cast<std::size_t>(i)]);
  }
  // P as a cubic in τ from time `at`, by the piece that holds `probe` (a time strictly
  // inside the law piece, so no breakpoint of s lies between).
  auto P_local = [&](double at, double probe, double* out) {
    std::fill(out, out + 4, 0.0);
    if (probe <= 0) return;
    if (probe >= T) {
      out[0] = P.back() + S * (at - T);
      out[1] = S;
      return;
    }
    int i = static_cast<int>(std::upper_bound(t0.begin(), t0.end(), probe) - t0.begin()) - 1;
    i = std::clamp(i, 0, N - 1);
    double c[4];
    piece_poly(i, c);
    const double d = at - t0[static_cast<std::size_t>(i)];
    out[0] = polynomial_value(c, 4, d);
    out[1] = c[1] + d * (2 * c[2] + 3 * c[3] * d);
    out[2] = c[2] + 3 * c[3] * d;
    out[3] = c[3];
  };
  std::vector<double> br;
  br.reserve(static_cast<std::size_t>(2 * N + 2));
  for (double x : t0) {
    br.push_back(x);
    br.push_back(x + w);
  }
  std::sort(br.begin(), br.end());
  TimeLaw law;
  for (double b : br) {
    if (law.t.empty() || b - law.t.back() > 1e-12 * (1 + T)) law.t.push_back(b);
  }
  law.t.back() = T + w;
  const int M = static_cast<int>(law.t.size()) - 1;
  law.c.assign(static_cast<std::size_t>(4 * M), 0.0);
  for (int j = 0; j < M; ++j) {
    const double a = law.t[static_cast<std::size_t>(j)], mid = 0.5 * (a + law.t[static_cast<std::size_t>(j + 1)]);
    double A[4], B[4];
    P_local(a, mid, A);
    P_local(a - w, mid - w, B);
    for (int q = 0; q < 4; ++q) law.c[static_cast<std::size_t>(4 * j + q)] = (A[q] - B[q]) / w;
  }
  return law;
}

/// A piece of the composed motion: its path range and its time law (s(t_k + τ)).
struct LawPiece {
  double s0, s1;
  double c[4];
};

/// q(t) of a cubic time law: each law piece split at the path knots it crosses, then
/// cubic ∘ cubic (degree 9).
Trajectory compose_time_law(const JointPath& path, const TimeLaw& law, std::vector<LawPiece>& pieces) {
  Trajectory tr;
  tr.dof = path.dof;
  tr.order = 10;
  tr.t.assign(1, 0.0);
  pieces.clear();
  const int M = static_cast<int>(law.t.size()) - 1;
  const double S = path.length();
  for (int j = 0; j < M; ++j) {
    const double t0 = law.t[static_cast<std::size_t>(j)], h = law.t[static_cast<std::size_t>(j + 1)] - t0;
    const double* c = &law.c[static_cast<std::size_t>(4 * j)];
    double a = 0.0;
    double sa = std::clamp(c[0], 0.0, S);
    const double s_end = std::clamp(polynomial_value(c, 4, h), 0.0, S);
    while (a < h) {
      const int k = path.piece_at(std::min(sa + 1e-12 * (1 + S), S));
      const double knot = path.s[static_cast<std::size_t>(k + 1)];
      double b = h;
      if (k + 1 < path.num_pieces() && s_end > knot + 1e-12 * (1 + S)) {
        // s_f is non-decreasing: bisect s_f(τ) = knot on [a, h].
        double lo = a, hi = h;
        for (int it = 0; it < 200 && hi - lo > 1e-15 * (1 + t0 + h); ++it) {
          const double m = 0.5 * (lo + hi);
          (polynomial_value(c, 4, m) < knot ? lo : hi) = m;
        }
        b = hi;
      }
      const double sb = b < h ? knot : s_end;
      if (b - a <= 1e-13 * (1 + h) && b < h) {
        a = b;
        sa = sb;
        continue;
      }
      LawPiece lp;
      lp.s0 = sa;
      lp.s1 = sb;
      lp.c[0] = polynomial_value(c, 4, a);
      lp.c[1] = c[1] + a * (2 * c[2] + 3 * c[3] * a);
      lp.c[2] = c[2] + 3 * c[3] * a;
      lp.c[3] = c[3];
      double inner[4] = {lp.c[0] - path.s[static_cast<std::size_t>(k)], lp.c[1], lp.c[2], lp.c[3]};
      tr.t.push_back(t0 + b);
      tr.coefficients.resize(tr.coefficients.size() + static_cast<std::size_t>(tr.dof * tr.order), 0.0);
      const int piece = tr.num_pieces() - 1;
      for (int q = 0; q < tr.dof; ++q) polynomial_compose(path.coeffs(k, q), 4, inner, 4, tr.coeffs(piece, q));
      pieces.push_back(lp);
      a = b;
      sa = sb;
    }
  }
  return tr;
}

/// Certified ratios of a composed motion, per piece: the largest |q̇|/v, |q̈|/a, |q⃛|/j
/// (exact, from the polynomials) and |τ|/T (a rigorous bound from the path enclosures).
struct PieceRatios {
  double velocity = 0, acceleration = 0, jerk = 0, torque = 0;
  bool jerk_from_sddd = true;  ///< the peak jerk comes mostly from q'·s⃛ (the window)
};
struct MotionCertificate {
  std::vector<PieceRatios> pieces;
  double velocity = 0, acceleration = 0, jerk = 0, torque = 0;  // worst ratios
  Eigen::VectorXd max_velocity, max_acceleration, max_jerk, max_drive_moment;
  bool holds(double tol) const {
    return velocity <= 1 + tol && acceleration <= 1 + tol && jerk <= 1 + tol && torque <= 1 + tol;
  }
};

/// `c`: the motion is the law's, c times slower (the law pieces are in the unslowed time).
MotionCertificate certify_motion(const JointPath& path, const Grid& g, const PathLimits& lim, const Trajectory& tr,
                                 const std::vector<LawPiece>& law, double c) {
  const int n = g.n;
  MotionCertificate m;
  m.max_velocity = m.max_acceleration = m.max_jerk = m.max_drive_moment = Eigen::VectorXd::Zero(n);
  m.pieces.resize(static_cast<std::size_t>(tr.num_pieces()));
  for (int k = 0; k < tr.num_pieces(); ++k) {
    PieceRatios& r = m.pieces[static_cast<std::size_t>(k)];
    const double h = tr.t[static_cast<std::size_t>(k + 1)] - tr.t[static_cast<std::size_t>(k)];
    const LawPiece& lp = law[static_cast<std::size_t>(k)];
    double worst_jerk = 0;
    for (int a = 0; a < n; ++a) {
      const double* cf = tr.coeffs(k, a);
      double at = 0;
      const double v = polynomial_max_abs(cf, tr.order, h, 1);
      const double acc = polynomial_max_abs(cf, tr.order, h, 2);
      const double jk = polynomial_max_abs(cf, tr.order, h, 3, &at);
      m.max_velocity[a] = std::max(m.max_velocity[a], v);
      m.max_acceleration[a] = std::max(m.max_acceleration[a], acc);
      m.max_jerk[a] = std::max(m.max_jerk[a], jk);
      r.velocity = std::max(r.velocity, v / lim.velocity[a]);
      if (lim.acceleration) r.acceleration = std::max(r.acceleration, acc / (*lim.acceleration)[a]);
      if (lim.jerk && jk / (*lim.jerk)[a] > r.jerk) {
        r.jerk = jk / (*lim.jerk)[a];
        // Split the jerk at its peak: q'·s⃛ against 3q''ṡs̈ + q'''ṡ³.
        const double tau = at / c;
        const double s = polynomial_value(lp.c, 4, tau);
        const int pk = path.piece_at(s);
        const double* qc = path.coeffs(pk, a);
        const double sig = s - path.s[static_cast<std::size_t>(pk)];
        const double dq = qc[1] + sig * (2 * qc[2] + 3 * qc[3] * sig);
        const double sddd = 6 * lp.c[3] / (c * c * c);
        r.jerk_from_sddd = std::abs(dq * sddd) >= 0.5 * jk;
      }
      worst_jerk = std::max(worst_jerk, jk);
    }
    if (g.torque) {
      // τ ∈ [a] s̈ + [b] ṡ² + [g] over the grid intervals the piece crosses.
      const double hl = h / c;
      double sd_lo, sd_hi, sdd_lo, sdd_hi;
      polynomial_range(lp.c, 4, hl, 1, sd_lo, sd_hi);
      polynomial_range(lp.c, 4, hl, 2, sdd_lo, sdd_hi);
      const double f = 1.0 / (c * c);
      sd_lo = std::max(0.0, sd_lo);
      const double x_lo = sd_lo * sd_lo * f, x_hi = sd_hi * sd_hi * f;
      sdd_lo *= f;
      sdd_hi *= f;
      int i0 = static_cast<int>(std::upper_bound(g.s.begin(), g.s.end(), lp.s0) - g.s.begin()) - 1;
      int i1 = static_cast<int>(std::lower_bound(g.s.begin(), g.s.end(), lp.s1) - g.s.begin()) - 1;
      i0 = std::clamp(i0, 0, g.N - 1);
      i1 = std::clamp(i1, i0, g.N - 1);
      for (int a = 0; a < n; ++a) {
        const double Tl = g.torque_limit[static_cast<std::size_t>(a)];
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int i = i0; i <= i1; ++i) {
          const auto e = static_cast<std::size_t>(i * n + a);
          const Interval A = g.ta[e], B = g.tb[e], G = g.tg[e];
          const double as[4] = {A.lo * sdd_lo, A.lo * sdd_hi, A.hi * sdd_lo, A.hi * sdd_hi};
          const double bs[4] = {B.lo * x_lo, B.lo * x_hi, B.hi * x_lo, B.hi * x_hi};
          lo = std::min(lo, *std::min_element(as, as + 4) + *std::min_element(bs, bs + 4) + G.lo);
          hi = std::max(hi, *std::max_element(as, as + 4) + *std::max_element(bs, bs + 4) + G.hi);
        }
        const double bound = std::max(hi, -lo);
        const double ratio = lim.gear_ratios.size() == n ? lim.gear_ratios[a] : 1.0;
        m.max_drive_moment[a] = std::max(m.max_drive_moment[a], bound / ratio);
        if (std::isfinite(Tl)) r.torque = std::max(r.torque, bound / Tl);
      }
    }
    m.velocity = std::max(m.velocity, r.velocity);
    m.acceleration = std::max(m.acceleration, r.acceleration);
    m.jerk = std::max(m.jerk, r.jerk);
    m.torque = std::max(m.torque, r.torque);
  }
  return m;
}

double gear(const PathLimits& lim, int a) { return lim.gear_ratios.size() > a ? lim.gear_ratios[a] : 1.0; }

/// One parameterisation, run as named phases on shared scratch data (the grid, the
/// scales, the profile): solve with lazy drive moments and local repairs, settle the drive
/// moments, record the jerk-free profile, smooth for jerk limits, round to whole periods.
/// Each phase returns false with `res` describing the failure.
class ToppRun {
 public:
  ToppRun(const JointPath& path, const PathLimits& lim, const ToppOptions& opt, int intervals, bool rest)
      : path_(path), lim_(lim), opt_(opt), n_(path.dof), g_(make_grid(path, lim, intervals)), solver_(g_, lim, rest) {
    res.details.rest_to_rest = rest;
    res.details.grid_intervals = g_.N;
    res.max_velocity = res.max_acceleration = res.max_jerk = res.max_drive_moment = Eigen::VectorXd::Zero(n_);
    sc_.velocity.assign(static_cast<std::size_t>(g_.N + 1), 1.0);
    sc_.acceleration.assign(static_cast<std::size_t>(g_.N), 1.0);
    sc_.torque.assign(static_cast<std::size_t>(g_.N), 1.0);
  }

  bool solve_jerk_free();
  bool certify_drive_moments();
  void record_profile();
  bool smooth_for_jerk();
  void compose_jerk_free();
  bool round_to_periods();
  void finish() {
    res.knot_times = std::move(knot_t_);
    res.ok = true;
  }

  ToppResult res;

 private:
  // Up to 4 sub-boxes where a drive moment binds; up to 32 around an infeasible stage,
  // before the limits are believed to allow no motion there.
  static constexpr int kMaxDepth = 2, kFailDepth = 5;

  bool fail(ToppFailure why, std::string message) {
    res.ok = false;
    res.failure = why;
    res.message = std::move(message);
    return false;
  }
  bool fail_profile(const Profile& p);
  bool refine(int i, int depth);
  bool activate(int i, std::uint32_t joints);
  bool settle_torques(bool& any_over);
  bool repair_kinematic(double& worst_v, double& worst_a);
  bool repair_smoothed(const MotionCertificate& cert, double& w);
  bool profile_torque(double f, Eigen::VectorXd& bound) const;
  void scale_maxima(double c) {
    res.max_velocity /= c;
    res.max_acceleration /= c * c;
    res.max_jerk /= c * c * c;
    res.details.slowdown *= c;
  }
  /// The uniform slow-down by c of the jerk-free profile: x and u scale by 1/c².
  void slow_down_profile(double c) {
    for (double& x : p_.x) x /= c * c;
    for (double& u : p_.u) u /= c * c;
    for (double& dt : p_.dt) dt *= c;
    scale_maxima(c);
  }

  const JointPath& path_;
  const PathLimits& lim_;
  const ToppOptions& opt_;
  const int n_;
  Grid g_;
  const Solver solver_;
  Scales sc_;
  Profile p_;
  // The neighbours constrained with a stage: the constrained stretch slows the motion
  // there, which moves the hard acceleration to the next unconstrained stage, so a fixed
  // window would walk a long acceleration phase a few stages per solve. The window
  // doubles with every solve that still finds a drive moment above its limit: log₂ N
  // solves at most.
  int activation_window_ = 2;
  std::vector<LawPiece> law_;
  std::vector<double> knot_t_;
};

bool ToppRun::fail_profile(const Profile& p) {
  const int i = std::max(0, p.failed_interval);
  const int k = g_.piece[static_cast<std::size_t>(i)];
  std::string why;
  ToppFailure reason = ToppFailure::kNoAdmissibleMotion;
  if (g_.torque) {
    // A drive that cannot hold the arm even at rest there.
    for (int a = 0; a < n_ && why.empty(); ++a) {
      const double T = g_.torque_limit[static_cast<std::size_t>(a)];
      const Interval G = g_.tg[static_cast<std::size_t>(i * n_ + a)];
      if (std::max(G.hi, -G.lo) > T) {
        std::ostringstream w;
        w.precision(4);
        w << "the drive moment of joint " << a + 1 << " needed to hold the arm against gravity (up to "
          << std::max(G.hi, -G.lo) / gear(lim_, a) << " N·m) exceeds its limit " << T / gear(lim_, a) << " N·m";
        why = w.str();
        reason = ToppFailure::kHoldingTorque;
      }
    }
  }
  if (why.empty()) why = "the limits leave no admissible motion along the path";
  std::ostringstream m;
  m.precision(4);
  m << why << " at s = " << g_.s[static_cast<std::size_t>(i)] << " (between path knots " << k + 1 << " and " << k + 2 << ")";
  res.failed_knot = k;
  return fail(reason, m.str());
}

bool ToppRun::refine(int i, int depth) {
  depth = std::min(depth, kFailDepth);
  if (!g_.torque || i < 0 || i >= g_.N || g_.depth[static_cast<std::size_t>(i)] >= depth) return false;
  enclose_interval(path_, lim_, g_, i, depth);
  return true;
}

bool ToppRun::activate(int i, std::uint32_t joints) {
  bool changed = false;
  for (int d = -activation_window_; d <= activation_window_; ++d) {
    const int j = i + d;
    if (j < 0 || j >= g_.N) continue;
    std::uint32_t& bits = g_.torque_active[static_cast<std::size_t>(j)];
    if ((bits | joints) == bits) continue;
    bits |= joints;
    refine(j, 0);
    changed = true;
  }
  return changed;
}

/// Drive moments are lazy constraints: after each solve every stage's torque is bounded
/// rigorously; a stage above its limit gets its own (then finer) enclosure and, if still
/// above, its torque constraints (and its neighbours'); a constrained stage near its limit
/// gets finer enclosures, which allow more. True when something changed (solve again).
bool ToppRun::settle_torques(bool& any_over) {
  const double tol = opt_.tolerance;
  bool changed = false;
  any_over = false;
  for (int i = 0; i < g_.N; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    double worst = 0;
    std::uint32_t over = 0, near = 0;  // joints above the limit, and close to it
    for (int a = 0; a < n_; ++a) {
      const double T = g_.torque_limit[static_cast<std::size_t>(a)];
      if (!std::isfinite(T)) continue;
      const Interval t = interval_torque(g_, p_.u[ii], p_.x[ii], p_.x[ii + 1], i, a);
      const double r = std::max(t.hi, -t.lo) / T;
      worst = std::max(worst, r);
      if (r > 1 + tol) over |= 1u << a;
      if (r > 0.9) near |= 1u << a;
    }
    if (over) {
      any_over = true;
      // Constrain it (its own enclosure first: the block's may be the reason) and,
      // where already constrained, tighten the bound.
      const bool was = (g_.torque_active[ii] | near) == g_.torque_active[ii];
      const bool own = refine(i, 0), constrained = activate(i, near);  // both, always
      changed |= own || constrained;
      if (was) changed |= refine(i, std::min(kMaxDepth, g_.depth[ii] + 1));
    } else if (near && g_.depth[ii] >= 0 && (g_.torque_active[ii] | near) != g_.torque_active[ii]) {
      changed |= activate(i, near);  // about to bind: constrain it now rather than next round
    } else if (worst > 0.97 && p_.binding[ii].kind == LimitKind::kDriveMoment) {
      if (g_.depth[ii] < kMaxDepth) changed |= refine(i, g_.depth[ii] + 1);  // tighter bounds allow more
    }
  }
  return changed;
}

/// The exact closed-form peaks of the profile (they give the maxima); an interval whose
/// velocity or acceleration exceeds gets its limits tightened by its exceedance. True
/// when one did (solve again).
bool ToppRun::repair_kinematic(double& worst_v, double& worst_a) {
  const double tol = opt_.tolerance;
  bool exceeded = false;
  worst_v = worst_a = 0;
  res.max_velocity.setZero();
  res.max_acceleration.setZero();
  res.max_jerk.setZero();
  for (int i = 0; i < g_.N; ++i) {
    double rv = 0, ra = 0;
    for (int a = 0; a < n_; ++a) {
      const IntervalPeaks pk = interval_peaks(g_, p_, i, a);
      res.max_velocity[a] = std::max(res.max_velocity[a], pk.velocity);
      res.max_acceleration[a] = std::max(res.max_acceleration[a], pk.acceleration);
      res.max_jerk[a] = std::max(res.max_jerk[a], pk.jerk);
      rv = std::max(rv, pk.velocity / lim_.velocity[a]);
      if (lim_.acceleration) ra = std::max(ra, pk.acceleration / (*lim_.acceleration)[a]);
    }
    worst_v = std::max(worst_v, rv);
    worst_a = std::max(worst_a, ra);
    const auto ii = static_cast<std::size_t>(i);
    if (rv > 1 + tol) {
      sc_.velocity[ii] *= (1 - 1e-7) / rv;
      sc_.velocity[ii + 1] *= (1 - 1e-7) / rv;
      exceeded = true;
    }
    if (ra > 1 + tol) {
      sc_.acceleration[ii] *= (1 - 1e-7) / ra;
      exceeded = true;
    }
  }
  return exceeded;
}

/// Phase 1, the jerk-free optimum. Its constraints hold on every interval by
/// construction; the exact peaks confirm it. Should rounding ever leave an exceedance,
/// that interval's limits are tightened and the profile solved again; after max_repairs
/// a uniform slow-down ends it.
bool ToppRun::solve_jerk_free() {
  for (int round = 0;; ++round) {
    p_ = solver_.solve(sc_);
    ++res.details.solves;
    if (!p_.ok) {
      // Refine around the failure before believing it.
      bool refined = false;
      for (int d = -2; d <= 2; ++d) {
        const int j = std::clamp(p_.failed_interval + d, 0, g_.N - 1);
        refined |= refine(j, std::max(kMaxDepth, g_.depth[static_cast<std::size_t>(j)] + 1));
      }
      if (refined) continue;
      return fail_profile(p_);
    }
    if (g_.torque && round < 60) {
      bool any_over = false;
      if (settle_torques(any_over)) {
        if (any_over) activation_window_ = std::min(2 * activation_window_, g_.N);
        continue;
      }
    }
    double worst_v = 0, worst_a = 0;
    if (!repair_kinematic(worst_v, worst_a)) break;
    if (res.details.repairs >= opt_.max_repairs) {
      slow_down_profile(std::max({1.0, worst_v, std::sqrt(worst_a)}) * (1 + 1e-12));
      break;
    }
    ++res.details.repairs;
  }
  res.acceleration_continuous = false;  // q̈ jumps where s̈ does, at the grid points
  return true;
}

/// The certified drive-moment bound of the profile, its dynamic part scaled by `f`
/// (a later uniform slow-down by c: f = 1/c²). True when every drive holds its limit.
bool ToppRun::profile_torque(double f, Eigen::VectorXd& bound) const {
  bool ok = true;
  bound = Eigen::VectorXd::Zero(n_);
  for (int i = 0; i < g_.N; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    for (int a = 0; a < n_; ++a) {
      const Interval t = interval_torque(g_, p_.u[ii], p_.x[ii], p_.x[ii + 1], i, a, f);
      const double m = std::max(t.hi, -t.lo);
      bound[a] = std::max(bound[a], m / gear(lim_, a));
      const double T = g_.torque_limit[static_cast<std::size_t>(a)];
      if (std::isfinite(T) && m > T * (1 + opt_.tolerance)) ok = false;
    }
  }
  return ok;
}

/// Phase 1b: the drive moments of the settled profile, certified; if the lazy constraints
/// did not settle, the smallest uniform slow-down that certifies them.
bool ToppRun::certify_drive_moments() {
  if (!g_.torque || profile_torque(1.0, res.max_drive_moment)) return true;
  // Not settled (should not happen: the window reaches every stage in log₂ N solves).
  // A uniform slow-down by c scales the dynamic part of every drive moment by 1/c²:
  // the smallest c that certifies them, by bisection, if the static part allows one.
  Eigen::VectorXd bound;
  if (profile_torque(0.0, bound)) {
    double lo = 0.0, hi = 1.0;  // f = 1/c²: lo certified, hi not
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (profile_torque(mid, bound) ? lo : hi) = mid;
    }
    if (lo > 0) slow_down_profile(1 / std::sqrt(lo));
  }
  if (profile_torque(1.0, res.max_drive_moment)) return true;
  return fail(ToppFailure::kTorqueUncertified,
              "the drive moments cannot be certified along the path, not even by a uniform slow-down (the "
              "moments needed to hold the arm there exceed a limit)");
}

/// The times of the jerk-free profile, its phase plane and its active limits.
void ToppRun::record_profile() {
  std::vector<double> grid_t(static_cast<std::size_t>(g_.N + 1), 0.0);
  for (int i = 0; i < g_.N; ++i) grid_t[static_cast<std::size_t>(i + 1)] = grid_t[static_cast<std::size_t>(i)] + p_.dt[static_cast<std::size_t>(i)];
  for (int idx : g_.knot_index) knot_t_.push_back(grid_t[static_cast<std::size_t>(idx)]);
  res.duration = grid_t.back();
  res.details.profile_s = g_.s;
  res.details.profile_t = grid_t;
  if (!opt_.phase_plane) return;
  res.details.phase.s = g_.s;
  const std::vector<double> mvc = solver_.maximum_velocity_curve(sc_);
  for (int j = 0; j <= g_.N; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    res.details.phase.sd.push_back(std::sqrt(p_.x[jj]));
    res.details.phase.sd_max.push_back(std::sqrt(mvc[jj]) / res.details.slowdown);
  }
  for (int i = 0; i < g_.N; ++i) {
    ActiveLimit a = p_.binding[static_cast<std::size_t>(i)];
    if (a.kind == LimitKind::kNone) continue;
    a.s0 = g_.s[static_cast<std::size_t>(i)];
    a.s1 = g_.s[static_cast<std::size_t>(i + 1)];
    a.t0 = grid_t[static_cast<std::size_t>(i)];
    a.t1 = grid_t[static_cast<std::size_t>(i + 1)];
    if (!res.details.active.empty() && res.details.active.back().kind == a.kind && res.details.active.back().joint == a.joint &&
        res.details.active.back().s1 == a.s0) {
      res.details.active.back().s1 = a.s1;
      res.details.active.back().t1 = a.t1;
    } else {
      res.details.active.push_back(a);
    }
  }
}

/// One repair of the smoothed motion from its certificate: a wider window where the
/// jerk comes from s⃛, tighter local limits where it comes from speed or where velocity,
/// acceleration or a drive moment exceed; the profile is solved again. False: the
/// re-solve failed (res says why).
bool ToppRun::repair_smoothed(const MotionCertificate& cert, double& w) {
  const double tol = opt_.tolerance;
  double window = 1.0;
  std::vector<double> fv(static_cast<std::size_t>(g_.N + 1), 1.0), fa(static_cast<std::size_t>(g_.N), 1.0),
      ft(static_cast<std::size_t>(g_.N), 1.0);
  bool local = false;
  for (std::size_t k = 0; k < cert.pieces.size(); ++k) {
    const PieceRatios& r = cert.pieces[k];
    double v = r.velocity, a = r.acceleration, t = r.torque;
    if (r.jerk > 1 + tol) {
      if (r.jerk_from_sddd) {
        window = std::max(window, r.jerk);
      } else {
        // Jerk from speed (the q''' and q'' terms): slow down there.
        v = std::max(v, std::cbrt(r.jerk));
        a = std::max(a, std::pow(r.jerk, 2.0 / 3.0));
      }
    }
    if (v <= 1 + tol && a <= 1 + tol && t <= 1 + tol) continue;
    local = true;
    const int i0 = std::clamp(static_cast<int>(std::upper_bound(g_.s.begin(), g_.s.end(), law_[k].s0) - g_.s.begin()) - 1, 0, g_.N - 1);
    const int i1 = std::clamp(static_cast<int>(std::lower_bound(g_.s.begin(), g_.s.end(), law_[k].s1) - g_.s.begin()) - 1, i0, g_.N - 1);
    for (int i = i0; i <= i1; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      fv[ii] = std::max(fv[ii], v);
      fv[ii + 1] = std::max(fv[ii + 1], v);
      fa[ii] = std::max(fa[ii], a);
      ft[ii] = std::max(ft[ii], t);
    }
  }
  if (window > 1 + tol) w *= std::min(4.0, window * 1.01);
  if (!local) return true;
  for (std::size_t i = 0; i < fv.size(); ++i) {
    if (fv[i] > 1 + tol) sc_.velocity[i] *= (1 - 1e-3) / fv[i];
  }
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i] > 1 + tol) sc_.acceleration[i] *= (1 - 1e-3) / fa[i];
    if (ft[i] > 1 + tol) {
      sc_.torque[i] *= (1 - 1e-3) / ft[i];
      if (g_.torque_active[i] != (1u << n_) - 1) {
        g_.torque_active[i] = (1u << n_) - 1;
        refine(static_cast<int>(i), 0);
      }
    }
  }
  ++res.details.repairs;
  p_ = solver_.solve(sc_);
  return p_.ok || fail_profile(p_);
}

/// Phase 2, jerk limits: smooth the time law (FIR window w), compose, certify every piece,
/// repair the window and the local limits, solve again; a uniform slow-down last.
bool ToppRun::smooth_for_jerk() {
  const double tol = opt_.tolerance;
  res.details.jerk_free_duration = res.duration;
  const Eigen::VectorXd& J = *lim_.jerk;
  double w = 1e-6;
  for (int a = 0; a < n_; ++a) w = std::max(w, res.max_acceleration[a] / J[a]);
  constexpr int kAttempts = 24;
  MotionCertificate cert;
  Trajectory tr;
  for (int attempt = 0;; ++attempt) {
    tr = compose_time_law(path_, smooth_time_law(g_, p_, w), law_);
    cert = certify_motion(path_, g_, lim_, tr, law_, 1.0);
    if (cert.holds(tol) || attempt + 1 >= kAttempts) break;
    if (!repair_smoothed(cert, w)) return false;
  }
  double c = 1.0;
  if (!cert.holds(tol)) {
    // Last resort: the whole motion slower (v/c, a/c², j/c³; torques re-certified).
    c = std::max({1.0, cert.velocity, std::sqrt(cert.acceleration), std::cbrt(cert.jerk), std::sqrt(cert.torque)}) *
        (1 + 1e-12);
    for (int k = 0; k < 200 && c < 1e3; ++k, c *= 1.05) {
      cert = certify_motion(path_, g_, lim_, slowed_down(tr, c), law_, c);
      if (cert.holds(tol)) break;
    }
    if (!cert.holds(tol)) return fail(ToppFailure::kJerkUncertified, "the jerk-limited motion could not be certified within the limits");
    tr = slowed_down(tr, c);
  }
  res.details.slowdown *= c;
  res.details.law_slowdown = c;
  res.trajectory = std::move(tr);
  res.duration = res.trajectory.duration();
  res.details.jerk_window = w;
  res.acceleration_continuous = true;
  res.max_velocity = cert.max_velocity;
  res.max_acceleration = cert.max_acceleration;
  res.max_jerk = cert.max_jerk;
  res.max_drive_moment = cert.max_drive_moment;
  if (opt_.phase_plane) {
    for (const LawPiece& lp : law_) {
      res.details.phase.smoothed_s.push_back(lp.s0);
      res.details.phase.smoothed_sd.push_back(lp.c[1] / c);
    }
    res.details.phase.smoothed_s.push_back(path_.length());
    res.details.phase.smoothed_sd.push_back(0.0);
  }
  res.details.profile_s.clear();
  res.details.profile_t.clear();
  for (std::size_t k = 0; k < law_.size(); ++k) {
    res.details.profile_s.push_back(law_[k].s0);
    res.details.profile_t.push_back(res.trajectory.t[k]);
  }
  res.details.profile_s.push_back(path_.length());
  res.details.profile_t.push_back(res.duration);
  // The time of each path knot: the composed pieces end at the knots.
  knot_t_.assign(1, 0.0);
  for (int k = 1; k < path_.num_pieces(); ++k) {
    const double sk = path_.s[static_cast<std::size_t>(k)];
    double tk = res.duration;
    for (std::size_t j = 0; j < law_.size(); ++j) {
      if (law_[j].s1 >= sk) {
        tk = res.trajectory.t[j + 1];
        break;
      }
    }
    knot_t_.push_back(tk);
  }
  knot_t_.push_back(res.duration);
  return true;
}

void ToppRun::compose_jerk_free() {
  res.trajectory = compose_constant_acceleration(path_, g_, p_);
  res.trajectory.t.back() = res.duration;
}

/// Phase 3, a whole number of controller periods: slow down to the next multiple, the
/// drive moments certified again.
bool ToppRun::round_to_periods() {
  if (opt_.period <= 0 || res.duration <= 0) return true;
  const double periods = std::ceil(res.duration / opt_.period - 1e-9);
  const double c = periods * opt_.period / res.duration;
  if (c <= 1 + 1e-15) return true;
  if (g_.torque) {
    Eigen::VectorXd bound;
    bool ok;
    if (lim_.jerk) {
      const MotionCertificate cc = certify_motion(path_, g_, lim_, slowed_down(res.trajectory, c), law_, c * res.details.law_slowdown);
      ok = cc.holds(opt_.tolerance);
      bound = cc.max_drive_moment;
    } else {
      ok = profile_torque(1.0 / (c * c), bound);
    }
    if (!ok) return fail(ToppFailure::kPeriodRounding, "the drive moments exceed a limit after rounding the duration up to whole output periods");
    res.max_drive_moment = bound;
  }
  if (!res.trajectory.t.empty()) {
    res.trajectory = slowed_down(res.trajectory, c);
    res.trajectory.t.back() = periods * opt_.period;
  }
  res.duration = periods * opt_.period;
  for (double& t : knot_t_) t *= c;
  knot_t_.back() = res.duration;
  for (double& t : res.details.profile_t) t *= c;
  res.details.profile_t.back() = res.duration;
  scale_maxima(c);
  return true;
}

}  // namespace

ToppResult time_optimal_parameterization(const JointPath& path, const PathLimits& lim, const ToppOptions& opt) {
  const int n = path.dof;
  if (path.num_pieces() == 0) {
    ToppResult res;
    res.max_velocity = res.max_acceleration = res.max_jerk = res.max_drive_moment = Eigen::VectorXd::Zero(n);
    res.ok = true;
    res.trajectory.dof = n;
    res.trajectory.order = 4;
    res.trajectory.t = {0.0};
    res.trajectory.coefficients.assign(path.coefficients.begin(), path.coefficients.begin() + n * 4);
    res.knot_times = {0.0};
    res.acceleration_continuous = true;
    return res;
  }
  const bool rest = lim.acceleration || lim.jerk || (lim.drive_moment && lim.model);
  const int intervals = opt.grid_intervals > 0 ? opt.grid_intervals : std::clamp(40 * path.num_pieces(), 200, 4000);
  ToppRun run(path, lim, opt, intervals, rest);
  if (!run.solve_jerk_free() || !run.certify_drive_moments()) return std::move(run.res);
  run.record_profile();
  if (lim.jerk) {
    if (!run.smooth_for_jerk()) return std::move(run.res);
  } else if (opt.trajectory) {
    run.compose_jerk_free();
  }
  if (!run.round_to_periods()) return std::move(run.res);
  run.finish();
  return std::move(run.res);
}

}  // namespace cellplan
