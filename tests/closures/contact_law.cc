// Contact law (doc/theory/model.md section 4, M11) against hand-computed
// values: effective mass, eta_n from e_n, collision time, the force for a
// given overlap and relative velocity, the tangential spring history and the
// Coulomb cap. The reference numbers are computed here by other algebraic
// routes than the implementation (or typed in from a hand calculation).

#include <deal.II/base/tensor.h>

#include <flotsam/closures/contact_law.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>

using dealii::Tensor;
namespace cl = flotsam::closures;

namespace
{
  unsigned int n_failed = 0;

  // Relative check; round-off level tolerances are printed as a bound only.
  void
  check(const std::string &what,
        const double       measured,
        const double       reference,
        const double       tolerance)
  {
    const double dev  = std::abs(measured - reference) / std::abs(reference);
    const bool   pass = dev <= tolerance;
    if (!pass)
      ++n_failed;
    std::cout << what << ": measured " << std::setprecision(10)
              << std::defaultfloat << measured << ", reference " << reference
              << ", relative tolerance " << std::scientific
              << std::setprecision(0) << tolerance << std::defaultfloat
              << ": " << (pass ? "PASS" : "FAIL") << std::endl;
  }

  // Absolute check for quantities whose reference is 0.
  void
  check_zero(const std::string &what, const double measured, const double tolerance)
  {
    const bool pass = std::abs(measured) <= tolerance;
    if (!pass)
      ++n_failed;
    std::cout << what << ": |measured| " << (pass ? "<= " : "> ")
              << std::scientific << std::setprecision(0) << tolerance
              << std::defaultfloat << ": " << (pass ? "PASS" : "FAIL")
              << std::endl;
  }

  cl::ContactLawParameters
  law(const double friction)
  {
    return {1e5, 2. / 7. * 1e5, 0.9, 0.5, friction};
  }
} // namespace

int
main()
{
  const double tight = 1e-13;

  std::cout << "--- effective mass" << std::endl;
  check("m_eff(2e-4, 6e-4)", cl::effective_mass(2e-4, 6e-4), 1.5e-4, tight);
  check("m_eff(m, m) = m/2", cl::effective_mass(3e-4, 3e-4), 1.5e-4, tight);

  std::cout << "--- damping coefficient (M11) and collision time" << std::endl;
  // Hand calculation for m_eff = 1e-3 kg, k_n = 1e5 N/m, e_n = 0.9:
  // sqrt(m k) = 10 kg/s, ln 0.9 = -0.1053605157, damping ratio
  // zeta = 1/sqrt(1 + (pi/ln e)^2) = 0.0335184491, eta_n = 2 zeta sqrt(m k)
  // = 0.6703689821 kg/s; t_c = sqrt(m/k) sqrt(pi^2 + ln^2 e)
  // = 3.143358910e-4 s.
  {
    const double m = 1e-3, k = 1e5, e = 0.9;
    const double eta = cl::normal_damping_coefficient(m, k, e);
    check("eta_n (hand value)", eta, 0.6703689821135274, 1e-12);
    check("t_c (hand value)", cl::collision_time(m, k, eta),
          3.143358910361501e-4, 1e-12);
  }
  // Over a range of parameters: the damping ratio from inverting
  // e = exp(-pi zeta / sqrt(1 - zeta^2)), and the closed form of t_c; then
  // the restitution coefficient recovered from the damped oscillator
  // solution x(t) = A exp(-zeta w0 t) sin(w_d t): e = exp(-zeta w0 t_c).
  for (const double e : {0.1, 0.5, 0.9, 0.99})
    for (const double m : {2e-4, 7e-3})
      {
        const double k     = (m < 1e-3) ? 1e5 : 3e3;
        const double l     = std::log(e);
        const double zeta  = 1. / std::sqrt(1. + (M_PI / l) * (M_PI / l));
        const double eta   = cl::normal_damping_coefficient(m, k, e);
        const double t_c   = cl::collision_time(m, k, eta);
        const double w0    = std::sqrt(k / m);
        const std::string tag = " (e_n " + std::to_string(e).substr(0, 4) +
                                ", m " + (m < 1e-3 ? "2e-4" : "7e-3") + ")";
        check("eta_n" + tag, eta, 2. * zeta * std::sqrt(m * k), 1e-12);
        check("t_c" + tag, t_c,
              std::sqrt(m / k) * std::sqrt(M_PI * M_PI + l * l), 1e-12);
        check("e_n recovered" + tag,
              std::exp(-0.5 * eta / m * t_c), e, 1e-12);
        check("damped frequency" + tag, M_PI / t_c,
              w0 * std::sqrt(1. - zeta * zeta), 1e-12);
      }
  // e_n = 1: no damping, t_c = pi sqrt(m/k).
  check_zero("eta_n (e_n = 1)", cl::normal_damping_coefficient(1e-3, 1e5, 1.),
             1e-300);
  check("t_c (e_n = 1)", cl::collision_time(1e-3, 1e5, 0.),
        M_PI * 1e-4, tight);

  std::cout << "--- force, 2D, no cap (friction 1)" << std::endl;
  // m_eff = 1e-3: eta_n = 0.67036898 kg/s, eta_t = 0.33518449 kg/s.
  // Overlap 1e-4 m, normal n = (0,1) (towards the partner), relative
  // velocity (partner - i) = (0.3, -0.5): approaching at 0.5 m/s.
  // F_n = (-k delta + eta_n v_n) n = (-10 - 0.33518449) n = -10.33518449 n.
  // Tangential: elongation 0 + v_t dt = (3e-7, 0) m,
  // F_t = k_t xi + eta_t v_t = 0.00857142857 + 0.10055535 = 0.10912678 N
  // along +x (i is dragged along with the partner); below mu |F_n|.
  const double eta = 0.6703689821135274;
  {
    Tensor<1, 2> n, v, xi;
    n[1] = 1.;
    v[0] = 0.3;
    v[1] = -0.5;
    const auto f = cl::linear_spring_dashpot(1e-4, n, v, eta, law(1.), 1e-6, xi);
    check("F_n,y", f.normal[1], -10.33518449105568, 1e-12);
    check_zero("F_n,x", f.normal[0], 1e-15);
    check("F_t,x", f.tangential[0],
          2. / 7. * 1e5 * 3e-7 + 0.5 * eta * 0.3, 1e-12);
    check("F_t,x (hand value)", f.tangential[0], 0.1091267759, 1e-9);
    check_zero("F_t,y", f.tangential[1], 1e-15);
    check("elongation x", xi[0], 3e-7, 1e-12);
    check_zero("elongation y", xi[1], 1e-22);

    // A second step: the history accumulates; a normal component of the
    // stored elongation is projected out first.
    xi[1] = 5e-7;
    const auto f2 = cl::linear_spring_dashpot(1e-4, n, v, eta, law(1.), 1e-6, xi);
    check("elongation x, second step", xi[0], 6e-7, 1e-12);
    check_zero("elongation y, second step (projected)", xi[1], 1e-22);
    check("F_t,x, second step", f2.tangential[0],
          2. / 7. * 1e5 * 6e-7 + 0.5 * eta * 0.3, 1e-12);
  }

  std::cout << "--- separating contact: the dashpot end phase is attractive"
            << std::endl;
  // Overlap 1e-7 m, separating at 0.5 m/s: -k delta + eta v_n
  // = -0.01 + 0.33518449 > 0, i.e. a force on i towards the partner.
  {
    Tensor<1, 2> n, v, xi;
    n[1] = 1.;
    v[1] = 0.5;
    const auto f = cl::linear_spring_dashpot(1e-7, n, v, eta, law(0.), 1e-6, xi);
    check("F_n,y (attractive)", f.normal[1], 0.3251844910567637, 1e-12);
  }

  std::cout << "--- Coulomb cap, 2D (friction 0.005)" << std::endl;
  // Same contact as above: mu |F_n| = 0.0516759224 N < 0.10912678 N, so
  // F_t = mu |F_n| along v_t, and the spring is reset so that
  // k_t xi + eta_t v_t equals the capped force.
  {
    const double mu = 0.005;
    Tensor<1, 2> n, v, xi;
    n[1] = 1.;
    v[0] = 0.3;
    v[1] = -0.5;
    const auto   f     = cl::linear_spring_dashpot(1e-4, n, v, eta, law(mu), 1e-6, xi);
    const double limit = mu * 10.33518449105568;
    check("|F_t| = mu |F_n|", f.tangential.norm(), limit, 1e-12);
    check("F_t,x (along v_t)", f.tangential[0], limit, 1e-12);
    check("elongation after cap",
          xi[0], (limit - 0.5 * eta * 0.3) / (2. / 7. * 1e5), 1e-12);
    check("k_t xi + eta_t v_t after cap",
          2. / 7. * 1e5 * xi[0] + 0.5 * eta * 0.3, limit, 1e-12);
  }
  // Friction 0: no tangential force at all.
  {
    Tensor<1, 2> n, v, xi;
    n[1] = 1.;
    v[0] = 0.3;
    v[1] = -0.5;
    const auto f = cl::linear_spring_dashpot(1e-4, n, v, eta, law(0.), 1e-6, xi);
    check_zero("|F_t| (friction 0)", f.tangential.norm(), 1e-300);
  }

  std::cout << "--- force, 3D, oblique normal, with cap (friction 0.01)"
            << std::endl;
  // n = (1,2,2)/3, relative velocity w = (0.4, -0.2, -0.6):
  // v_n = (0.4 - 0.4 - 1.2)/3 = -0.4, v_t = w + 0.4 n
  // = (0.5333333, 0.0666667, -0.3333333), |v_t| = 0.6324555.
  // Overlap 2e-5 m: F_n = -(2 + 0.4 eta_n) n = -2.26814759 n.
  // Uncapped F_t = k_t v_t dt + eta_t v_t = (k_t 1e-6 + eta_t) v_t,
  // |F_t| = 0.36265435 > mu |F_n| = 0.0226814759: capped, along v_t.
  {
    Tensor<1, 3> n, w, xi;
    n[0] = 1. / 3.;
    n[1] = 2. / 3.;
    n[2] = 2. / 3.;
    w[0] = 0.4;
    w[1] = -0.2;
    w[2] = -0.6;
    const auto f = cl::linear_spring_dashpot(2e-5, n, w, eta, law(0.01), 1e-6, xi);
    const double fn = 2. + 0.4 * eta;
    check("|F_n|", f.normal.norm(), fn, 1e-12);
    check("F_n . n", f.normal * n, -fn, 1e-12);
    Tensor<1, 3> v_t;
    v_t[0] = 0.4 + 0.4 / 3.;
    v_t[1] = -0.2 + 0.8 / 3.;
    v_t[2] = -0.6 + 0.8 / 3.;
    check("|v_t| (hand value)", v_t.norm(), 0.6324555320, 1e-9);
    check("|F_t| = mu |F_n|", f.tangential.norm(), 0.01 * fn, 1e-12);
    check("F_t . v_t / |v_t| (along v_t)", f.tangential * v_t / v_t.norm(),
          0.01 * fn, 1e-12);
    check_zero("F_t . n", f.tangential * n, 1e-15);
    check_zero("elongation . n", xi * n, 1e-20);
  }

  std::cout << (n_failed == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return n_failed == 0 ? 0 : 1;
}
