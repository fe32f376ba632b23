#ifndef flotsam_closures_contact_law_h
#define flotsam_closures_contact_law_h

#include <deal.II/base/tensor.h>

#include <cmath>

// Linear spring-dashpot contact law (Cundall & Strack 1979) with the damping
// chosen to reproduce a restitution coefficient exactly (doc/theory/model.md
// M11). See doc/theory/dem.md.
namespace flotsam::closures
{
  inline double
  effective_mass(const double m_i, const double m_j)
  {
    return m_i * m_j / (m_i + m_j);
  }

  // (M11): eta_n = 2 sqrt(m_eff k_n) |ln e_n| / sqrt(pi^2 + ln^2 e_n)
  inline double
  normal_damping_coefficient(const double m_eff,
                             const double k_n,
                             const double e_n)
  {
    const double log_e = std::log(e_n);
    return 2. * std::sqrt(m_eff * k_n) * std::abs(log_e) /
           std::sqrt(M_PI * M_PI + log_e * log_e);
  }

  // Duration of a linear damped contact: half a period of the damped
  // oscillator, t_c = pi / sqrt(k_n/m_eff - eta_n^2/(4 m_eff^2)).
  inline double
  collision_time(const double m_eff, const double k_n, const double eta_n)
  {
    return M_PI /
           std::sqrt(k_n / m_eff - eta_n * eta_n / (4. * m_eff * m_eff));
  }

  struct ContactLawParameters
  {
    double normal_stiffness;
    double tangential_stiffness;
    double restitution;
    double tangential_damping_ratio; // eta_t / eta_n
    double friction_coefficient;
  };

  template <int dim>
  struct ContactForce
  {
    dealii::Tensor<1, dim> normal;     // on particle i
    dealii::Tensor<1, dim> tangential; // on particle i, at the contact point
  };

  // Force on particle i from a contact with overlap > 0 along unit normal n
  // (pointing from i to its partner). relative_velocity is the velocity of
  // the partner's contact point minus that of i's. The tangential spring
  // elongation is history: it is rotated into the current tangent plane,
  // advanced by dt and truncated at the Coulomb limit, in place.
  template <int dim>
  inline ContactForce<dim>
  linear_spring_dashpot(const double                  overlap,
                        const dealii::Tensor<1, dim> &n,
                        const dealii::Tensor<1, dim> &relative_velocity,
                        const double                  eta_n,
                        const ContactLawParameters   &law,
                        const double                  dt,
                        dealii::Tensor<1, dim>       &tangential_elongation)
  {
    ContactForce<dim> f;
    const double      v_n = relative_velocity * n;
    // Attractive damping at the end of the contact is kept: the restitution
    // coefficient of (M11) is exact only with it.
    f.normal = (-law.normal_stiffness * overlap + eta_n * v_n) * n;

    const dealii::Tensor<1, dim> v_t = relative_velocity - v_n * n;
    tangential_elongation -= (tangential_elongation * n) * n;
    tangential_elongation += v_t * dt;

    const double eta_t = law.tangential_damping_ratio * eta_n;
    f.tangential = law.tangential_stiffness * tangential_elongation + eta_t * v_t;

    const double limit = law.friction_coefficient * f.normal.norm();
    const double f_t   = f.tangential.norm();
    if (f_t > limit)
      {
        if (f_t > 0.)
          {
            f.tangential *= limit / f_t;
            // Sliding: the spring holds exactly the Coulomb force.
            tangential_elongation =
              (law.tangential_stiffness > 0.) ?
                (f.tangential - eta_t * v_t) / law.tangential_stiffness :
                dealii::Tensor<1, dim>();
          }
        else
          tangential_elongation = dealii::Tensor<1, dim>();
      }
    return f;
  }
} // namespace flotsam::closures

#endif
