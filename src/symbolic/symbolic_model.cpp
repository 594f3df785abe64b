#include "cellplan/symbolic_model.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

namespace cellplan {
namespace {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::numeric;
using GiNaC::symbol;

/// A number as an exact integer when it is one to 1e-12 (URDF rotations such as
/// rpy = (0, π/2, 0) would otherwise leave 6e-17 terms), else a float.
ex clean(double x) {
  const double r = std::round(x);
  if (std::abs(x - r) < 1e-12) return numeric(static_cast<long>(r));
  // The shortest decimal that reads back as x, as an exact rational: 0.45 -> 9/20.
  // Exact coefficients keep sin² + cos² cancellations exact.
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
  const std::string text(buf, res.ptr);
  const auto e = text.find('e');
  std::string mantissa = text.substr(0, e);
  int exponent = std::stoi(text.substr(e + 1));
  const auto dot = mantissa.find('.');
  if (dot != std::string::npos) {
    exponent -= static_cast<int>(mantissa.size() - dot - 1);
    mantissa.erase(dot, 1);
  }
  numeric value(mantissa.c_str());
  const numeric ten(10);
  return exponent >= 0 ? value * GiNaC::pow(ten, exponent) : value / GiNaC::pow(ten, -exponent);
}

matrix identity4() {
  matrix m(4, 4);
  for (unsigned i = 0; i < 4; ++i) m(i, i) = 1;
  return m;
}

matrix homogeneous(const matrix& R, const matrix& p) {
  matrix T = identity4();
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) T(i, j) = R(i, j);
    T(i, 3) = p(i, 0);
  }
  return T;
}

/// Rodrigues: R = I + sin q [a]× + (1 − cos q) [a]×² for a unit axis a.
matrix rotation(const Eigen::Vector3d& a, const ex& q) {
  matrix K(3, 3);
  K(0, 1) = clean(-a.z());
  K(0, 2) = clean(a.y());
  K(1, 0) = clean(a.z());
  K(1, 2) = clean(-a.x());
  K(2, 0) = clean(-a.y());
  K(2, 1) = clean(a.x());
  matrix I(3, 3);
  for (unsigned i = 0; i < 3; ++i) I(i, i) = 1;
  const matrix K2 = K.mul(K);
  matrix R(3, 3);
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) R(i, j) = (I(i, j) + GiNaC::sin(q) * K(i, j) + (1 - GiNaC::cos(q)) * K2(i, j)).expand();
  }
  return R;
}

matrix block(const matrix& T, unsigned r0, unsigned c0, unsigned rows, unsigned cols) {
  matrix m(rows, cols);
  for (unsigned i = 0; i < rows; ++i) {
    for (unsigned j = 0; j < cols; ++j) m(i, j) = T(r0 + i, c0 + j);
  }
  return m;
}

}  // namespace

namespace detail {

/// Prints an expression with its sums and products in a fixed order (sorted by their
/// printed form): GiNaC orders terms by hashes that change from run to run, and the
/// equations and the generated code must not. `c` selects C++ syntax.
std::string print_sorted(const ex& e, bool c, bool latex = false) {
  using GiNaC::is_a;
  if (is_a<numeric>(e)) {
    const numeric x = GiNaC::ex_to<numeric>(e);
    std::ostringstream o;
    if (x.is_integer()) {
      o << x;
      if (c) o << ".0";
    } else if (x.is_rational()) {
      if (c) o << "(" << x.numer() << ".0/" << x.denom() << ".0)";
      else if (latex) o << (x.is_negative() ? "-" : "") << "\\frac{" << GiNaC::abs(x.numer()) << "}{" << x.denom() << "}";
      else o << x.numer() << "/" << x.denom();
    } else {
      o.precision(17);
      o << x.to_double();
    }
    return o.str();
  }
  if (is_a<symbol>(e)) {
    const std::string name = GiNaC::ex_to<symbol>(e).get_name();
    if (!latex) return name;
    // q1 -> q_{1}; m_upper_arm -> \mathrm{m\_upper\_arm}
    if (name.size() > 1 && name[0] == 'q' && std::isdigit(static_cast<unsigned char>(name[1]))) return "q_{" + name.substr(1) + "}";
    std::string escaped;
    for (char ch : name) escaped += ch == '_' ? std::string("\\_") : std::string(1, ch);
    return "\\mathrm{" + escaped + "}";
  }
  if (is_a<GiNaC::add>(e)) {
    std::vector<std::pair<std::string, bool>> terms;  // |term|, negative
    for (std::size_t i = 0; i < e.nops(); ++i) {
      const ex t = e.op(i);
      ex coeff = 1, rest = t;
      if (is_a<numeric>(t)) {
        coeff = t;
        rest = 1;
      } else if (is_a<GiNaC::mul>(t) && is_a<numeric>(t.op(t.nops() - 1))) {
        coeff = t.op(t.nops() - 1);
        rest = t / coeff;
      }
      const bool negative = GiNaC::ex_to<numeric>(coeff).is_negative();
      const ex magnitude = negative ? -t : t;
      terms.emplace_back(print_sorted(magnitude, c, latex), negative);
    }
    std::sort(terms.begin(), terms.end());
    std::string out;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      if (i == 0) out += terms[i].second ? "-" : "";
      else out += terms[i].second ? " - " : " + ";
      out += terms[i].first;
    }
    return "(" + out + ")";
  }
  if (is_a<GiNaC::mul>(e)) {
    std::vector<std::string> factors;
    std::string coeff;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      if (is_a<numeric>(e.op(i))) coeff = print_sorted(e.op(i), c, latex);
      else factors.push_back(print_sorted(e.op(i), c, latex));
    }
    std::sort(factors.begin(), factors.end());
    std::string out = coeff;
    for (const std::string& f : factors) out += (out.empty() ? "" : latex ? " " : "*") + f;
    return out;
  }
  if (is_a<GiNaC::power>(e)) {
    const std::string base = print_sorted(e.op(0), c, latex);
    const ex exponent = e.op(1);
    if (latex) return base + "^{" + print_sorted(exponent, false, true) + "}";
    if (c) {
      if (exponent.is_equal(2)) return "(" + base + "*" + base + ")";
      return "std::pow(" + base + ", " + print_sorted(exponent, c) + ")";
    }
    return base + "^" + print_sorted(exponent, c);
  }
  if (is_a<GiNaC::function>(e)) {
    std::string args;
    for (std::size_t i = 0; i < e.nops(); ++i) args += (i ? ", " : "") + print_sorted(e.op(i), c, latex);
    const std::string fn = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (latex) return "\\" + fn + " " + args;
    return (c ? "std::" : "") + fn + "(" + args + ")";
  }
  std::ostringstream o;  // anything else, as GiNaC prints it
  if (c) o << GiNaC::csrc_double;
  o << e;
  return o.str();
}

}  // namespace detail

ex trig_simplify(const ex& e) {
  const ex w = GiNaC::wild(0);
  ex r = e.expand();
  for (int it = 0; it < 3; ++it) {
    const ex next = r.subs(GiNaC::pow(GiNaC::sin(w), 2) == 1 - GiNaC::pow(GiNaC::cos(w), 2), GiNaC::subs_options::algebraic).expand();
    if (next.is_equal(r)) break;
    r = next;
  }
  return r;
}

SymbolicModel symbolic_model(const RobotModel& model, const PlanningGroup& group, const SymbolicOptions& options) {
  SymbolicModel m;
  m.robot = model.name;
  m.joint_names = group.joint_names;
  const int n = group.dof();
  for (int a = 0; a < n; ++a) m.q.emplace_back("q" + std::to_string(a + 1));
  std::map<int, int> group_of_q;  // model q index -> group coordinate
  for (int a = 0; a < n; ++a) group_of_q[group.q_indices[static_cast<std::size_t>(a)]] = a;

  auto parameter = [&](const std::string& name, double value) -> ex {
    if (!options.symbols || value == 0.0) return clean(value);
    symbol s(name);
    m.parameters.emplace_back(s, value);
    return s;
  };
  auto vec = [&](const Eigen::Vector3d& v, const std::string& prefix) {
    matrix out(3, 1);
    const char* axis[3] = {"x", "y", "z"};
    for (unsigned i = 0; i < 3; ++i) out(i, 0) = parameter(prefix + "_" + axis[i], v[static_cast<Eigen::Index>(i)]);
    return out;
  };

  // Forward kinematics of every link (parents before children).
  std::vector<matrix> T(model.links.size(), identity4());
  for (const Joint& j : model.joints) {
    matrix Rpj(3, 3);
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = 0; c < 3; ++c) Rpj(r, c) = clean(j.X_PJ.linear()(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)));
    }
    const matrix X_PJ = homogeneous(Rpj, vec(j.X_PJ.translation(), j.name));
    matrix motion = identity4();
    if (j.q_index >= 0) {
      const auto it = group_of_q.find(j.q_index);
      const ex qj = it != group_of_q.end() ? ex(m.q[static_cast<std::size_t>(it->second)]) : clean(group.q_home[j.q_index]);
      if (j.type == JointType::kPrismatic) {
        for (unsigned i = 0; i < 3; ++i) motion(i, 3) = clean(j.axis[static_cast<Eigen::Index>(i)]) * qj;
      } else {
        const matrix R = rotation(j.axis, qj);
        for (unsigned r = 0; r < 3; ++r) {
          for (unsigned c = 0; c < 3; ++c) motion(r, c) = R(r, c);
        }
      }
    }
    const matrix Tc = T[static_cast<std::size_t>(j.parent_link)].mul(X_PJ).mul(motion);
    matrix e(4, 4);
    for (unsigned r = 0; r < 4; ++r) {
      for (unsigned c = 0; c < 4; ++c) e(r, c) = trig_simplify(Tc(r, c));
    }
    T[static_cast<std::size_t>(j.child_link)] = e;
  }
  const matrix& T_WT = T[static_cast<std::size_t>(group.tool_link)];
  m.p_WT = block(T_WT, 0, 3, 3, 1);
  m.R_WT = block(T_WT, 0, 0, 3, 3);

  // Geometric Jacobian: linear part ∂p/∂q; angular part from ∂R Rᵀ (skew).
  m.J = matrix(6, static_cast<unsigned>(n));
  const matrix Rt = m.R_WT.transpose();
  for (int a = 0; a < n; ++a) {
    const auto ua = static_cast<unsigned>(a);
    for (unsigned i = 0; i < 3; ++i) m.J(i, ua) = trig_simplify(m.p_WT(i, 0).diff(m.q[ua]));
    matrix dR(3, 3);
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = 0; c < 3; ++c) dR(r, c) = m.R_WT(r, c).diff(m.q[ua]);
    }
    const matrix W = dR.mul(Rt);  // [ω]×
    m.J(3, ua) = trig_simplify(W(2, 1));
    m.J(4, ua) = trig_simplify(W(0, 2));
    m.J(5, ua) = trig_simplify(W(1, 0));
  }
  if (!options.dynamics) return m;

  // Metric and gravity from every link with mass.
  m.metric = matrix(static_cast<unsigned>(n), static_cast<unsigned>(n));
  m.gravity = matrix(static_cast<unsigned>(n), 1);
  const ex g = options.symbols ? ex(m.g) : clean(9.80665);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Link& link = model.links[l];
    if (link.inertial.mass == 0.0 && link.inertial.I_Com_L.isZero(0.0)) continue;
    const ex mass = parameter("m_" + link.name, link.inertial.mass);
    const matrix R = block(T[l], 0, 0, 3, 3);
    const matrix p = block(T[l], 0, 3, 3, 1);
    matrix X = p.add(R.mul(vec(link.inertial.p_LCom, "c_" + link.name)));
    matrix Theta(3, 3);
    const char* ax[3] = {"x", "y", "z"};
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = r; c < 3; ++c) {
        const ex v = parameter(std::string("I_") + link.name + "_" + ax[r] + ax[c],
                               link.inertial.I_Com_L(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)));
        Theta(r, c) = v;
        Theta(c, r) = v;
      }
    }
    const ex trace = Theta(0, 0) + Theta(1, 1) + Theta(2, 2);
    matrix binet(3, 3);  // ϑ = ½ tr Θ I − Θ
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = 0; c < 3; ++c) binet(r, c) = (r == c ? trace / 2 : ex(0)) - Theta(r, c);
    }
    std::vector<matrix> dX, dR;
    for (int a = 0; a < n; ++a) {
      matrix x(3, 1), r3(3, 3);
      for (unsigned i = 0; i < 3; ++i) x(i, 0) = X(i, 0).diff(m.q[static_cast<std::size_t>(a)]);
      for (unsigned i = 0; i < 3; ++i) {
        for (unsigned j = 0; j < 3; ++j) r3(i, j) = R(i, j).diff(m.q[static_cast<std::size_t>(a)]);
      }
      dX.push_back(x);
      dR.push_back(r3);
    }
    for (int a = 0; a < n; ++a) {
      const auto ua = static_cast<unsigned>(a);
      m.gravity(ua, 0) = m.gravity(ua, 0) - mass * g * dX[ua](2, 0);
      const matrix Ra = dR[ua].mul(binet);
      for (int b = a; b < n; ++b) {
        const auto ub = static_cast<unsigned>(b);
        ex e = 0;
        for (unsigned i = 0; i < 3; ++i) e += mass * dX[ua](i, 0) * dX[ub](i, 0);
        for (unsigned i = 0; i < 3; ++i) {
          for (unsigned j = 0; j < 3; ++j) e += Ra(i, j) * dR[ub](i, j);
        }
        m.metric(ua, ub) = m.metric(ua, ub) + e;
      }
    }
  }
  for (unsigned a = 0; a < static_cast<unsigned>(n); ++a) {
    m.gravity(a, 0) = trig_simplify(m.gravity(a, 0));
    for (unsigned b = a; b < static_cast<unsigned>(n); ++b) {
      m.metric(a, b) = trig_simplify(m.metric(a, b));
      m.metric(b, a) = m.metric(a, b);
    }
  }
  // Γ_abc = ½ (∂_b g_ac + ∂_c g_ab − ∂_a g_bc).
  for (int a = 0; a < n; ++a) {
    matrix G(static_cast<unsigned>(n), static_cast<unsigned>(n));
    for (int b = 0; b < n; ++b) {
      for (int c = b; c < n; ++c) {
        const auto ua = static_cast<unsigned>(a), ub = static_cast<unsigned>(b), uc = static_cast<unsigned>(c);
        const ex e = (m.metric(ua, uc).diff(m.q[ub]) + m.metric(ua, ub).diff(m.q[uc]) - m.metric(ub, uc).diff(m.q[ua])) / 2;
        G(ub, uc) = trig_simplify(e);
        G(uc, ub) = G(ub, uc);
      }
    }
    m.christoffel.push_back(G);
  }
  return m;
}

ex goal_function(const SymbolicModel& m, bool with_rotation) {
  ex F = 0;
  for (unsigned i = 0; i < 3; ++i) {
    const symbol X("X" + std::to_string(i + 1));
    F += GiNaC::pow(X - m.p_WT(i, 0), 2);
  }
  if (with_rotation) {
    for (unsigned i = 0; i < 3; ++i) {
      for (unsigned j = 0; j < 3; ++j) {
        const symbol E("E" + std::to_string(i + 1) + std::to_string(j + 1));
        F += GiNaC::pow(E - m.R_WT(i, j), 2);
      }
    }
  }
  return F;
}

double evaluate(const SymbolicModel& m, const ex& e, const Eigen::VectorXd& q) {
  GiNaC::exmap values;
  for (std::size_t a = 0; a < m.q.size(); ++a) values[m.q[a]] = q[static_cast<Eigen::Index>(a)];
  for (const auto& [s, v] : m.parameters) values[s] = v;
  values[m.g] = 9.80665;
  const ex r = e.subs(values).evalf();
  return GiNaC::ex_to<numeric>(r).to_double();
}

namespace {

template <typename Print>
std::string print_all(const SymbolicModel& m, Print print) {
  std::ostringstream out;
  const auto n = static_cast<unsigned>(m.q.size());
  out << "robot " << m.robot << ", " << n << " joints:";
  for (std::size_t a = 0; a < m.joint_names.size(); ++a) out << " q" << a + 1 << " = " << m.joint_names[a];
  out << "\n\nFORWARD KINEMATICS f(q) (guided point, hand orientation):\n";
  const char* xyz[3] = {"1", "2", "3"};
  for (unsigned i = 0; i < 3; ++i) print(out, std::string("f(") + xyz[i] + ")", m.p_WT(i, 0));
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) print(out, std::string("E(") + xyz[i] + "," + xyz[j] + ")", m.R_WT(i, j));
  }
  out << "\nJACOBIAN J (rows 1-3 velocity of the guided point, 4-6 angular velocity):\n";
  for (unsigned i = 0; i < 6; ++i) {
    for (unsigned a = 0; a < n; ++a) print(out, "J(" + std::to_string(i + 1) + "," + std::to_string(a + 1) + ")", m.J(i, a));
  }
  if (!m.christoffel.empty()) {
    out << "\nCOEFFICIENTS OF THE KINETIC ENERGY (METRIC) G(a,b) = g_ab:\n";
    for (unsigned a = 0; a < n; ++a) {
      for (unsigned b = a; b < n; ++b) print(out, "G(" + std::to_string(a + 1) + "," + std::to_string(b + 1) + ")", m.metric(a, b));
    }
    out << "\nCHRISTOFFEL SYMBOLS GAM(a,b,c) = Gamma_abc (b <= c; symmetric in b, c):\n";
    for (unsigned a = 0; a < n; ++a) {
      for (unsigned b = 0; b < n; ++b) {
        for (unsigned c = b; c < n; ++c) {
          print(out, "GAM(" + std::to_string(a + 1) + "," + std::to_string(b + 1) + "," + std::to_string(c + 1) + ")",
                m.christoffel[a](b, c));
        }
      }
    }
    out << "\nGENERALIZED FORCES KU(a) = Q_a (gravity; the drive moments add z_as M^s):\n";
    for (unsigned a = 0; a < n; ++a) print(out, "KU(" + std::to_string(a + 1) + ")", m.gravity(a, 0));
  }
  if (!m.parameters.empty()) {
    out << "\nPARAMETERS:\n";
    for (const auto& [s, v] : m.parameters) out << "  " << s << " = " << v << "\n";
  }
  return out.str();
}

}  // namespace

std::string equations_text(const SymbolicModel& m) {
  return print_all(m, [](std::ostream& out, const std::string& name, const ex& e) {
    if (e.is_zero()) return;
    out << "  " << name << " = " << detail::print_sorted(e, false) << "\n";
  });
}

std::string equations_latex(const SymbolicModel& m) {
  std::string body = print_all(m, [](std::ostream& out, const std::string& name, const ex& e) {
    if (e.is_zero()) return;
    out << "\\[ \\mathrm{" << name << "} = " << detail::print_sorted(e, false, true) << " \\]\n";
  });
  return "% Generated by cellplan equations --format latex\n" + body;
}

std::string equations_cpp(const SymbolicModel& m, const std::string& name) {
  const auto n = static_cast<unsigned>(m.q.size());
  // sin q_a and cos q_a once per call, only those a function uses.
  GiNaC::exmap trig;
  std::vector<symbol> s, c;
  for (unsigned a = 0; a < n; ++a) {
    s.emplace_back("s" + std::to_string(a + 1));
    c.emplace_back("c" + std::to_string(a + 1));
    trig[GiNaC::sin(m.q[a])] = s.back();
    trig[GiNaC::cos(m.q[a])] = c.back();
  }
  std::ostringstream out;
  // One function: its assignments, preceded by the sines and cosines they use.
  auto function = [&](const std::string& signature, const std::vector<std::pair<std::string, ex>>& assignments) {
    std::vector<ex> rhs;
    for (const auto& a : assignments) rhs.push_back(a.second.subs(trig));
    out << signature << " {\n";
    for (unsigned a = 0; a < n; ++a) {
      bool uses_s = false, uses_c = false;
      for (const ex& e : rhs) {
        uses_s |= e.has(s[a]);
        uses_c |= e.has(c[a]);
      }
      if (uses_s) out << "  const double s" << a + 1 << " = std::sin(q[" << a << "]);\n";
      if (uses_c) out << "  const double c" << a + 1 << " = std::cos(q[" << a << "]);\n";
    }
    bool uses_q = false;
    for (const ex& e : rhs) {
      for (unsigned a = 0; a < n; ++a) uses_q |= e.has(s[a]) || e.has(c[a]) || e.has(m.q[a]);
    }
    if (!uses_q) out << "  (void)q;\n";
    for (std::size_t i = 0; i < rhs.size(); ++i) {
      out << "  " << assignments[i].first << " = " << detail::print_sorted(rhs[i], true) << ";\n";
    }
    out << "}\n\n";
  };
  out << "// Generated by `cellplan equations CELL --format cpp --name " << name << "` from the robot '" << m.robot
      << "'.\n// Do not edit: tests/symbolic_test.cpp checks it is up to date and equals the generic code.\n"
      << "#include <cmath>\n\n#include \"cellplan/generated_kinematics.h\"\n\nnamespace cellplan::generated::" << name
      << " {\n\n";
  std::vector<std::pair<std::string, ex>> pose;
  for (unsigned i = 0; i < 3; ++i) pose.emplace_back("p[" + std::to_string(i) + "]", m.p_WT(i, 0));
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) pose.emplace_back("R[" + std::to_string(3 * i + j) + "]", m.R_WT(i, j));
  }
  for (unsigned a = 0; a < n; ++a) {
    for (unsigned i = 0; i < 6; ++i) pose.emplace_back("J[" + std::to_string(6 * a + i) + "]", m.J(i, a));
  }
  out << "/// Position p[3] and rotation R[9] (row-major) of the guided frame; J[6*" << n << "] column-major.\n";
  function("void tool_pose_jacobian(const double* q, double* p, double* R, double* J)", pose);
  if (!m.christoffel.empty()) {
    std::vector<std::pair<std::string, ex>> mm, gam, grav;
    for (unsigned a = 0; a < n; ++a) {
      for (unsigned b = 0; b < n; ++b) mm.emplace_back("M[" + std::to_string(n * a + b) + "]", m.metric(a, b));
    }
    for (unsigned a = 0; a < n; ++a) {
      for (unsigned b = 0; b < n; ++b) {
        for (unsigned cc = 0; cc < n; ++cc) gam.emplace_back("G[" + std::to_string((a * n + b) * n + cc) + "]", m.christoffel[a](b, cc));
      }
    }
    for (unsigned a = 0; a < n; ++a) grav.emplace_back("Q[" + std::to_string(a) + "]", m.gravity(a, 0));
    out << "/// The metric g_ab, row-major M[" << n * n << "].\n";
    function("void mass_matrix(const double* q, double* M)", mm);
    out << "/// Christoffel symbols of the first kind, G[(a*" << n << " + b)*" << n << " + c] = Gamma_abc.\n";
    function("void christoffel(const double* q, double* G)", gam);
    out << "/// Generalized gravity forces Q[" << n << "] (standard gravity).\n";
    function("void gravity(const double* q, double* Q)", grav);
  }
  out << "}  // namespace cellplan::generated::" << name << "\n";
  return out.str();
}

}  // namespace cellplan
