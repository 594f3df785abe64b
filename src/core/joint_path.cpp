#include "cellplan/joint_path.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

namespace cellplan {

int JointPath::piece_at(double s_value) const {
  if (num_pieces() <= 0) return 0;
  const int k = static_cast<int>(std::upper_bound(s.begin(), s.end(), s_value) - s.begin()) - 1;
  return std::clamp(k, 0, num_pieces() - 1);
}

void JointPath::evaluate(double s_value, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const {
  q.resize(dof);
  dq.resize(dof);
  ddq.resize(dof);
  const int k = piece_at(s_value);
  const double u = num_pieces() > 0 ? std::clamp(s_value, 0.0, length()) - s[static_cast<std::size_t>(k)] : 0.0;
  for (int a = 0; a < dof; ++a) {
    const double* c = coeffs(k, a);
    q[a] = c[0] + u * (c[1] + u * (c[2] + u * c[3]));
    dq[a] = c[1] + u * (2 * c[2] + u * 3 * c[3]);
    ddq[a] = 2 * c[2] + u * 6 * c[3];
  }
}

Eigen::VectorXd JointPath::position(double s_value) const {
  Eigen::VectorXd q, dq, ddq;
  evaluate(s_value, q, dq, ddq);
  return q;
}

void path_piece_range(const JointPath& path, int piece, int joint, int derivative, double& lo, double& hi) {
  const double* c = path.coeffs(piece, joint);
  const double h = path.s[static_cast<std::size_t>(piece + 1)] - path.s[static_cast<std::size_t>(piece)];
  double p[4];
  int order = 4 - derivative;
  for (int i = 0; i < order; ++i) {
    double f = 1;
    for (int j = 0; j < derivative; ++j) f *= i + derivative - j;
    p[i] = f * c[i + derivative];
  }
  auto value = [&](double u) {
    double v = 0;
    for (int i = order - 1; i >= 0; --i) v = v * u + p[i];
    return v;
  };
  lo = hi = value(0);
  const double e = value(h);
  lo = std::min(lo, e);
  hi = std::max(hi, e);
  if (order == 3 && p[2] != 0) {  // quadratic: one vertex
    const double u = -p[1] / (2 * p[2]);
    if (u > 0 && u < h) {
      const double v = value(u);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  } else if (order == 4) {  // cubic: roots of the quadratic derivative
    const double A = 3 * p[3], B = 2 * p[2], C = p[1];
    double roots[2];
    int count = 0;
    if (A == 0) {
      if (B != 0) roots[count++] = -C / B;
    } else {
      const double disc = B * B - 4 * A * C;
      if (disc >= 0) {
        const double sq = std::sqrt(disc);
        // Numerically stable pair of roots.
        const double qq = -0.5 * (B + (B >= 0 ? sq : -sq));
        if (qq != 0) roots[count++] = qq / A;
        if (qq != 0) roots[count++] = C / qq;
        else roots[count++] = 0.0;
      }
    }
    for (int i = 0; i < count; ++i) {
      if (roots[i] > 0 && roots[i] < h) {
        const double v = value(roots[i]);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
}

namespace {

double knot_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& v, KnotSpacing rule) {
  const Eigen::VectorXd d = (b - a).cwiseAbs().cwiseQuotient(v);
  switch (rule) {
    case KnotSpacing::kTimeScale: return d.maxCoeff();
    case KnotSpacing::kChordal: return d.norm();
    case KnotSpacing::kCentripetal: return std::sqrt(d.norm());
    case KnotSpacing::kUniform: return 1.0;
  }
  return d.maxCoeff();
}

/// The cubic spline pieces of every joint through (s_k, q_k) with the given ends.
void fit_splines(const std::vector<double>& s, const std::vector<Eigen::VectorXd>& q, PathEnds ends, JointPath& path) {
  const int K = static_cast<int>(s.size()) - 1;
  const int n = path.dof;
  path.s = s;
  path.coefficients.assign(static_cast<std::size_t>(std::max(K, 1)) * static_cast<std::size_t>(n) * 4, 0.0);
  if (K == 0) {
    for (int a = 0; a < n; ++a) path.coefficients[static_cast<std::size_t>(a) * 4] = q[0][a];
    return;
  }
  std::vector<double> h(static_cast<std::size_t>(K + 1), 0.0);
  for (int k = 1; k <= K; ++k) h[static_cast<std::size_t>(k)] = s[static_cast<std::size_t>(k)] - s[static_cast<std::size_t>(k - 1)];
  // Tridiagonal system for the moments M_k = q''(s_k): sub, diag, super; Thomas
  // factors are joint-independent.
  const auto size = static_cast<std::size_t>(K + 1);
  std::vector<double> sub(size, 0.0), diag(size, 1.0), sup(size, 0.0);
  for (int k = 1; k < K; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    sub[kk] = h[kk];
    diag[kk] = 2 * (h[kk] + h[kk + 1]);
    sup[kk] = h[kk + 1];
  }
  if (ends == PathEnds::kClamped) {
    diag[0] = 2 * h[1];
    sup[0] = h[1];
    sub[size - 1] = h[size - 1];
    diag[size - 1] = 2 * h[size - 1];
  }
  std::vector<double> cp(size), inv(size);
  for (std::size_t k = 0; k < size; ++k) {
    const double den = diag[k] - (k > 0 ? sub[k] * cp[k - 1] : 0.0);
    inv[k] = 1.0 / den;
    cp[k] = sup[k] * inv[k];
  }
  std::vector<double> rhs(size), M(size);
  for (int a = 0; a < n; ++a) {
    for (int k = 0; k <= K; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      double r = 0.0;
      if (k > 0 && k < K) {
        r = 6 * ((q[kk + 1][a] - q[kk][a]) / h[kk + 1] - (q[kk][a] - q[kk - 1][a]) / h[kk]);
      } else if (ends == PathEnds::kClamped) {
        r = k == 0 ? 6 * (q[1][a] - q[0][a]) / h[1] : -6 * (q[kk][a] - q[kk - 1][a]) / h[kk];
      }
      rhs[kk] = r;
    }
    // Forward sweep, back substitution.
    double prev = 0;
    for (std::size_t k = 0; k < size; ++k) {
      prev = (rhs[k] - (k > 0 ? sub[k] * prev : 0.0)) * inv[k];
      M[k] = prev;
    }
    for (std::size_t k = size - 1; k-- > 0;) M[k] -= cp[k] * M[k + 1];
    for (int k = 0; k < K; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double hk = h[kk + 1];
      double* c = &path.coefficients[(kk * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)) * 4];
      c[0] = q[kk][a];
      c[1] = (q[kk + 1][a] - q[kk][a]) / hk - hk * (2 * M[kk] + M[kk + 1]) / 6;
      c[2] = M[kk] / 2;
      c[3] = (M[kk + 1] - M[kk]) / (6 * hk);
    }
  }
}

}  // namespace

JointPathResult make_joint_path(const std::vector<Eigen::VectorXd>& configurations, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const JointPathOptions& opt) {
  assert(!configurations.empty());
  assert((v.array() > 0).all());
  JointPathResult res;
  JointPath& path = res.path;
  const int n = static_cast<int>(configurations.front().size());
  path.dof = n;

  std::vector<Eigen::VectorXd> q;
  std::vector<int> source;  // input point of each knot, −1 for inserted knots
  for (std::size_t k = 0; k < configurations.size(); ++k) {
    if (!q.empty() && (configurations[k] - q.back()).cwiseAbs().maxCoeff() <= 1e-12) {
      res.notes.push_back("support points " + std::to_string(k) + " and " + std::to_string(k + 1) +
                          " have the same configuration; merged into one knot");
    } else {
      q.push_back(configurations[k]);
      source.push_back(static_cast<int>(k));
    }
  }
  std::vector<double> s{0.0};
  for (std::size_t k = 1; k < q.size(); ++k) s.push_back(s.back() + knot_distance(q[k - 1], q[k], v, opt.knots));

  // Depth of each piece: how often the piece it came from was halved.
  std::vector<int> depth(s.size() > 1 ? s.size() - 1 : 0, 0);
  constexpr int kMaxDepth = 12;  // a piece is halved at most 12 times (1/4096 of its length)
  for (;;) {
    fit_splines(s, q, opt.ends, path);
    // Exact position check of every piece; collect the pieces that overshoot.
    std::vector<int> bad;
    int worst_joint = -1, worst_piece = -1;
    double worst = 0;
    for (int k = 0; k < path.num_pieces(); ++k) {
      bool piece_bad = false;
      for (int a = 0; a < n; ++a) {
        double lo, hi;
        path_piece_range(path, k, a, 0, lo, hi);
        const double over = std::max(hi - upper[a], lower[a] - lo);
        if (over > 1e-12) {
          piece_bad = true;
          if (over > worst) {
            worst = over;
            worst_joint = a;
            worst_piece = k;
          }
        }
      }
      if (piece_bad) bad.push_back(k);
    }
    if (bad.empty()) break;
    // Halve each overshooting piece and its neighbours: near a configuration close to a
    // bound the spline approaches the straight segments, whose overshoot shrinks with
    // the piece length.
    std::vector<int> split;
    for (int k : bad) {
      for (int j : {k - 1, k, k + 1}) {
        if (j >= 0 && j < path.num_pieces() && depth[static_cast<std::size_t>(j)] < kMaxDepth &&
            (split.empty() || split.back() < j)) {
          split.push_back(j);
        }
      }
    }
    const bool exhausted = split.empty() || path.inserted_knots + static_cast<int>(split.size()) > opt.max_limit_insertions ||
                           std::any_of(bad.begin(), bad.end(), [&](int k) { return depth[static_cast<std::size_t>(k)] >= kMaxDepth; });
    if (exhausted) {
      res.ok = false;
      std::ostringstream m;
      m.precision(4);
      int before = worst_piece;
      while (before > 0 && source[static_cast<std::size_t>(before)] < 0) --before;
      int after = worst_piece + 1;
      while (after + 1 < static_cast<int>(source.size()) && source[static_cast<std::size_t>(after)] < 0) ++after;
      m << "the path leaves the position range of joint " << worst_joint + 1 << " by " << worst
        << " rad between support points " << source[static_cast<std::size_t>(before)] + 1 << " and "
        << source[static_cast<std::size_t>(after)] + 1 << " (a configuration at the bound where the motion turns)";
      res.message = m.str();
      break;
    }
    for (auto it = split.rbegin(); it != split.rend(); ++it) {
      const auto k = static_cast<std::size_t>(*it);
      q.insert(q.begin() + static_cast<long>(k) + 1, 0.5 * (q[k] + q[k + 1]));
      s.insert(s.begin() + static_cast<long>(k) + 1, 0.5 * (s[k] + s[k + 1]));
      source.insert(source.begin() + static_cast<long>(k) + 1, -1);
      const int d = ++depth[k];
      depth.insert(depth.begin() + static_cast<long>(k) + 1, d);
      ++path.inserted_knots;
    }
  }
  if (path.inserted_knots > 0) {
    res.notes.push_back(std::to_string(path.inserted_knots) +
                        " path knot(s) inserted to keep the spline inside the joint position limits");
  }
  // Each input point maps to the knot of its (first equal) configuration.
  path.knot_of_point.assign(configurations.size(), 0);
  std::size_t j = 0;
  int knot = 0;
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    while (j < source.size() && (source[j] < 0 || source[j] <= static_cast<int>(i))) {
      if (source[j] >= 0) knot = static_cast<int>(j);
      ++j;
    }
    path.knot_of_point[i] = knot;
  }
  return res;
}

}  // namespace cellplan
