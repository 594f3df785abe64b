#include "cellplan/polynomial.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cellplan {

int polynomial_derivative(const double* c, int order, int d, double* out) {
  double tmp[kMaxPolynomialOrder];
  std::copy(c, c + order, tmp);
  int m = order;
  for (int k = 0; k < d && m > 1; ++k) {
    for (int i = 1; i < m; ++i) tmp[i - 1] = i * tmp[i];
    --m;
  }
  if (d >= order) {
    out[0] = 0.0;
    return 1;
  }
  std::copy(tmp, tmp + m, out);
  return m;
}

int polynomial_real_roots(const double* c, int order, double lo, double hi, double* out) {
  int degree = order - 1;
  while (degree > 0 && c[degree] == 0.0) --degree;
  if (degree <= 0) return 0;
  if (degree == 1) {
    const double r = -c[0] / c[1];
    if (r > lo && r < hi) {
      out[0] = r;
      return 1;
    }
    return 0;
  }
  double dc[kMaxPolynomialOrder];
  for (int i = 1; i <= degree; ++i) dc[i - 1] = i * c[i];
  double edges[kMaxPolynomialOrder + 1];
  edges[0] = lo;
  const int crit = polynomial_real_roots(dc, degree, lo, hi, edges + 1);
  edges[crit + 1] = hi;
  int count = 0;
  for (int i = 0; i <= crit; ++i) {
    double a = edges[i], b = edges[i + 1];
    double fa = polynomial_value(c, degree + 1, a);
    const double fb = polynomial_value(c, degree + 1, b);
    if (fa == 0.0) {
      if (a > lo && (count == 0 || out[count - 1] < a)) out[count++] = a;
      continue;
    }
    if ((fa < 0) == (fb < 0)) continue;
    for (int it = 0; it < 200 && b - a > 1e-15 * std::max(1.0, std::abs(a)); ++it) {
      const double m = 0.5 * (a + b);
      const double fm = polynomial_value(c, degree + 1, m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    out[count++] = 0.5 * (a + b);
  }
  return count;
}

void polynomial_range(const double* c, int order, double h, int d, double& lo, double& hi) {
  double dc[kMaxPolynomialOrder];
  const int m = polynomial_derivative(c, order, d, dc);
  lo = hi = dc[0];
  const double end = polynomial_value(dc, m, h);
  lo = std::min(lo, end);
  hi = std::max(hi, end);
  if (m <= 2) return;
  double ddc[kMaxPolynomialOrder];
  const int mm = polynomial_derivative(dc, m, 1, ddc);
  double roots[kMaxPolynomialOrder];
  const int count = polynomial_real_roots(ddc, mm, 0.0, h, roots);
  for (int i = 0; i < count; ++i) {
    const double v = polynomial_value(dc, m, roots[i]);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

double polynomial_max_abs(const double* c, int order, double h, int d, double* where) {
  double dc[kMaxPolynomialOrder];
  const int m = polynomial_derivative(c, order, d, dc);
  double best = std::abs(dc[0]), at = 0.0;
  const double end = std::abs(polynomial_value(dc, m, h));
  if (end > best) {
    best = end;
    at = h;
  }
  if (m > 2) {
    double ddc[kMaxPolynomialOrder];
    const int mm = polynomial_derivative(dc, m, 1, ddc);
    double roots[kMaxPolynomialOrder];
    const int count = polynomial_real_roots(ddc, mm, 0.0, h, roots);
    for (int i = 0; i < count; ++i) {
      const double v = std::abs(polynomial_value(dc, m, roots[i]));
      if (v > best) {
        best = v;
        at = roots[i];
      }
    }
  }
  if (where) *where = at;
  return best;
}

int polynomial_compose(const double* outer, int outer_order, const double* inner, int inner_order, double* out) {
  const int order = (outer_order - 1) * (inner_order - 1) + 1;
  assert(order <= kMaxPolynomialOrder);
  // Horner in polynomials: r = outer[m−1]; r = r·inner + outer[i].
  double r[kMaxPolynomialOrder] = {0};
  int r_order = 1;
  r[0] = outer[outer_order - 1];
  for (int i = outer_order - 2; i >= 0; --i) {
    double next[kMaxPolynomialOrder] = {0};
    for (int p = 0; p < r_order; ++p) {
      for (int q = 0; q < inner_order; ++q) next[p + q] += r[p] * inner[q];
    }
    r_order = r_order + inner_order - 1;
    next[0] += outer[i];
    std::copy(next, next + r_order, r);
  }
  std::fill(out, out + order, 0.0);
  std::copy(r, r + std::min(r_order, order), out);
  return order;
}

}  // namespace cellplan
