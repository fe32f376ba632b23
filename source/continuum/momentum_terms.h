// The terms of the two momentum equations on a cell
// (doc/theory/two_fluid.md), apart so that each can be read and tested
// alone (tests/continuum/momentum_terms): those integrated at the
// quadrature points, and the lumped inertia, drag and particle terms of
// each node. Private to source/continuum.
#ifndef flotsam_source_continuum_momentum_terms_h
#define flotsam_source_continuum_momentum_terms_h

#include <deal.II/base/tensor.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/two_fluid_parameters.h>

#include "discrete_operators.h"

#include <algorithm>
#include <array>
#include <vector>

namespace flotsam::continuum::internal
{
  // The fields of the momentum equations on a cell, read once from the
  // local (ghosted) arrays and evaluated at every quadrature point, so that
  // the terms share them.
  template <int dim>
  struct MomentumCellFields
  {
    static constexpr unsigned int n_vertices = 1u << dim;

    explicit MomentumCellFields(const unsigned int n_q)
      : eps_m(n_q)
      , eps_p(n_q)
      , theta(n_q)
      , u_g(n_q)
      , u_m(n_q)
      , grad_u_g(n_q)
      , grad_u_m(n_q)
    {}

    void
    gather(const CellNodes<dim> &nodes, const double *eps_m_l, const double *eps_p_l,
           const double *theta_l, const double *u_l)
    {
      eps_m_v = nodes.scalar(eps_m_l);
      eps_p_v = nodes.scalar(eps_p_l);
      theta_v = nodes.scalar(theta_l);
      u_g_v   = nodes.vector(u_l, 0);
      u_m_v   = nodes.vector(u_l, dim);
    }

    void
    evaluate(const dealii::FEValues<dim> &fv)
    {
      for (unsigned int q = 0; q < eps_m.size(); ++q)
        {
          eps_m[q]    = value_at(fv, eps_m_v, q);
          eps_p[q]    = value_at(fv, eps_p_v, q);
          theta[q]    = value_at(fv, theta_v, q);
          u_g[q]      = value_at(fv, u_g_v, q);
          u_m[q]      = value_at(fv, u_m_v, q);
          grad_u_g[q] = gradient_at(fv, u_g_v, q);
          grad_u_m[q] = gradient_at(fv, u_m_v, q);
        }
    }

    std::array<double, n_vertices>                 eps_m_v, eps_p_v, theta_v;
    std::array<dealii::Tensor<1, dim>, n_vertices> u_g_v, u_m_v;
    std::vector<double>                            eps_m, eps_p, theta;
    std::vector<dealii::Tensor<1, dim>>            u_g, u_m;
    std::vector<dealii::Tensor<2, dim>>            grad_u_g, grad_u_m;
  };

  // The medium's stress at a point: Theta, the kinetic pressure P_kin and
  // the viscosities mu (kinetic plus Schaeffer's frictional) and lambda of
  // the granular temperature model. Below the dilute limit no kinetic
  // stress.
  struct MediumStress
  {
    double theta = 0., p_kin = 0., mu = 0., lambda = 0.;
  };

  // em: eps_m clamped to [0, 1]; e_eff: em, at least the dilute limit;
  // eps_p: the particles' fraction; theta_node: Theta interpolated from the
  // nodes (the granular energy equation's state); beta: the gas-medium drag
  // coefficient.
  template <int dim>
  inline MediumStress
  medium_stress(const TwoFluidParameters &prm, const double em, const double e_eff,
                const double eps_p, const double theta_node, const double beta,
                const dealii::Tensor<2, dim> &grad_u_m)
  {
    const auto  &m = prm.medium;
    MediumStress s;
    if (em >= kinetic_theory_dilute_limit)
      {
        const auto D = closures::strain_rate_invariants<dim>(grad_u_m);
        // Lun's mu* takes beta_gm / eps_m.
        const KineticStress k = prm.granular_temperature->kinetic_stress(
          {em, closures::radial_distribution_function(em, m), theta_node, beta / e_eff,
           D.trace, D.D_colon_D},
          m);
        s = {k.theta, k.p_kin, k.mu, k.lambda};
      }
    const double mu_friction = closures::schaeffer_frictional_viscosity(
      closures::frictional_pressure(1. - em - eps_p, prm.packed_void_fraction()),
      closures::deviatoric_strain_rate_invariant<dim>(grad_u_m), prm.friction_angle);
    s.mu += mu_friction;
    return s;
  }

  // The convection of one phase, phi_v eps rho (u . grad phi_w), on the
  // scalar dofs (the same for each velocity component).
  template <int dim>
  inline void
  add_convection(dealii::FullMatrix<double> &conv, const dealii::FEValues<dim> &fv,
                 const unsigned int q, const double eps, const double rho,
                 const dealii::Tensor<1, dim> &u, const double JxW)
  {
    const unsigned int n = conv.m();
    for (unsigned int v = 0; v < n; ++v)
      {
        const double phi = fv.shape_value(v, q);
        for (unsigned int w = 0; w < n; ++w)
          conv(v, w) += phi * eps * rho * (u * fv.shape_grad(w, q)) * JxW;
      }
  }

  // The viscous stress of both phases, 2 mu S(u) : S(phi) + lambda div u
  // div phi, on the velocity dofs (component comp[i], vertex vertex[i];
  // the gas components come first). The shape function of component a at
  // vertex v is e_a phi_v: its symmetric gradient is
  // S = (e_a (x) g_v + g_v (x) e_a)/2 and its divergence g_v[a], so
  // S_i : S_j = (delta_ab g_v.g_w + g_v[b] g_w[a])/2.
  template <int dim>
  inline void
  add_viscous_stress(dealii::FullMatrix<double> &cell_matrix, const dealii::FEValues<dim> &fv,
                     const unsigned int q, const std::vector<unsigned int> &comp,
                     const std::vector<unsigned int> &vertex, const double mu_g,
                     const double lambda_g, const double mu_m, const double lambda_m,
                     const double JxW)
  {
    const unsigned int n_v = cell_matrix.m();
    for (unsigned int i = 0; i < n_v; ++i)
      {
        const bool                    is_gas = comp[i] < dim;
        const unsigned int            a      = comp[i] % dim;
        const dealii::Tensor<1, dim> &g_v    = fv.shape_grad(vertex[i], q);
        const double                  two_mu = 2. * (is_gas ? mu_g : mu_m) * JxW;
        const double                  lambda = (is_gas ? lambda_g : lambda_m) * JxW;
        for (unsigned int j = 0; j < n_v; ++j)
          if ((comp[j] < dim) == is_gas)
            {
              const unsigned int            b   = comp[j] % dim;
              const dealii::Tensor<1, dim> &g_w = fv.shape_grad(vertex[j], q);
              const double SS = 0.5 * ((a == b ? g_v * g_w : 0.) + g_v[b] * g_w[a]);
              cell_matrix(i, j) += two_mu * SS + lambda * g_v[a] * g_w[b];
            }
      }
  }

  // The lumped integrals of one node of a cell [per unit volume times its
  // volume]: int phi_v, and eps_g rho_g / dt, eps_m rho_m / dt and beta_gm
  // times phi_v.
  struct LumpedNode
  {
    double volume, inertia_gas, inertia_medium, drag;
  };

  // The lumped terms on the row of velocity dof i (one component of one
  // phase at the node) and of the same component of the other phase at the
  // node (partner): inertia a (u - u^n), the gas-medium drag
  // beta (u - u_partner), implicit in both phases so that what one phase
  // loses the other gains, and the particles' drag K (u - u^n) + f V with
  // K their implicit coefficient and f their force density at u^n
  // (ParticleSources).
  inline void
  add_lumped_node_terms(dealii::FullMatrix<double> &cell_matrix,
                        dealii::Vector<double> &cell_rhs, const unsigned int i,
                        const unsigned int partner, const bool is_gas, const LumpedNode &node,
                        const double particle_coefficient_density, const double u_old,
                        const double particle_force_density)
  {
    const double inertia              = is_gas ? node.inertia_gas : node.inertia_medium;
    const double particle_coefficient = particle_coefficient_density * node.volume;
    cell_matrix(i, i) += inertia + node.drag + particle_coefficient;
    cell_matrix(i, partner) -= node.drag;
    cell_rhs(i) += (inertia + particle_coefficient) * u_old + particle_force_density * node.volume;
  }
} // namespace flotsam::continuum::internal

#endif
