// Real polynomials of low degree: evaluation, derivatives, composition, real roots
// in an interval and exact extrema. The timing stages certify their limits with these:
// on every piece of a trajectory the motion is a polynomial, and the largest |q̇|,
// |q̈| or |q⃛| is attained at an end or at a real root of the next derivative.
//
// A polynomial of order m (degree m − 1) is the coefficient array c[0..m−1] of
// Σ c_i u^i. Orders up to kMaxPolynomialOrder (degree 9: a cubic path composed
// with a cubic time law).
#pragma once

namespace cellplan {

constexpr int kMaxPolynomialOrder = 10;

/// Σ c_i u^i (Horner). Inline: the timing stages' inner loops call it per piece.
inline double polynomial_value(const double* c, int order, double u) {
  double v = c[order - 1];
  for (int i = order - 2; i >= 0; --i) v = v * u + c[i];
  return v;
}

/// The coefficients of the d-th derivative (order − d of them, at least one).
/// Returns the order of the result.
int polynomial_derivative(const double* c, int order, int d, double* out);

/// The real roots of Σ c_i u^i in the open interval (lo, hi), ascending, into out
/// (at most order − 1 of them). Between consecutive roots of the derivative the
/// polynomial is monotone, so each holds at most one root, found by bisection to
/// machine precision. Roots of even multiplicity that do not change sign are found
/// only when they coincide with a root of the derivative. Degree ≤ 9.
int polynomial_real_roots(const double* c, int order, double lo, double hi, double* out);

/// max |p^(d)(u)| over u ∈ [0, h], exactly: at the ends and at the real roots of
/// p^(d+1). When `where` is given it receives the u of the maximum.
double polynomial_max_abs(const double* c, int order, double h, int d, double* where = nullptr);

/// The smallest and largest value of p^(d) on [0, h].
void polynomial_range(const double* c, int order, double h, int d, double& lo, double& hi);

/// outer(inner(u)) as a polynomial in u: order (outer_order − 1)·(inner_order − 1) + 1,
/// which must not exceed kMaxPolynomialOrder. Returns the order of the result.
int polynomial_compose(const double* outer, int outer_order, const double* inner, int inner_order, double* out);

}  // namespace cellplan
