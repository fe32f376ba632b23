#include <deal.II/base/mpi.h>

#include <flotsam/continuum/two_fluid_solver.h>

#include "discrete_operators.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  template <int dim>
  typename TwoFluidSolver<dim>::IterationChange
  TwoFluidSolver<dim>::measure_iteration_change(const Vector &previous_eps,
                                                const Vector &previous_u,
                                                const Vector &previous_theta) const
  {
    // The largest changes, and for the rms norm the volume-weighted sums
    // of the squared changes of eps_m (over the nodes holding medium
    // before or after), of the velocities (the medium's where it is
    // present after) and of Theta, each with its sum of volumes.
    double eps_min = 1., eps_max = 0., d_eps = 0., d_u = 0., u_max = 0.;
    double d_theta = 0., theta_max = 0.;
    std::array<double, 6> squares{};
    bool   finite  = true;
    const double *e_l = local_values(eps_m), *u_l = local_values(u),
                 *u_prev_l = local_values(previous_u);
    const auto e = owned_nodes.scalar(eps_m), e_prev = owned_nodes.scalar(previous_eps),
               th = owned_nodes.scalar(theta), th_prev = owned_nodes.scalar(previous_theta),
               volumes = owned_nodes.scalar(lumped_volume);
    const auto u_n = owned_nodes.velocity(u), u_prev = owned_nodes.velocity(previous_u);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      {
        finite    = finite && std::isfinite(e[k]) && std::isfinite(th[k]);
        eps_min   = std::min(eps_min, e[k]);
        eps_max   = std::max(eps_max, e[k]);
        d_eps     = std::max(d_eps, std::abs(e[k] - e_prev[k]));
        d_theta   = std::max(d_theta, std::abs(th[k] - th_prev[k]));
        theta_max = std::max(theta_max, th[k]);
        if (prm.convergence_norm != ConvergenceNorm::rms)
          continue;
        const double volume = volumes[k];
        if (std::max(e[k], e_prev[k]) >= internal::medium_presence_limit)
          {
            squares[0] += volume * (e[k] - e_prev[k]) * (e[k] - e_prev[k]);
            squares[1] += volume;
          }
        for (unsigned int c = 0; c < 2 * dim; ++c)
          if (c < dim || e[k] >= internal::medium_presence_limit)
            {
              const double change = u_n(k, c) - u_prev(k, c);
              squares[2] += volume * change * change;
              squares[3] += volume;
            }
        const double theta_change = th[k] - th_prev[k];
        squares[4] += volume * theta_change * theta_change;
        squares[5] += volume;
      }
    // Per node, over the ghosts too (each is another rank's owned
    // value, so the maxima over all ranks are those of the owned
    // nodes): the medium velocity counts only where there is medium
    // after this iteration, the fraction the next one transports; where
    // the medium has just left, its change is bounded by the eps_m test.
    for (unsigned int node = 0; node < node_velocity_lids.size(); ++node)
      for (unsigned int c = 0; c < 2 * dim; ++c)
        {
          const double value = u_l[node_velocity_lids[node][c]];
          finite = finite && std::isfinite(value);
          if (c >= dim && e_l[node] < internal::medium_presence_limit)
            continue;
          d_u   = std::max(d_u, std::abs(value - u_prev_l[node_velocity_lids[node][c]]));
          u_max = std::max(u_max, std::abs(value));
        }
    finite  = Utilities::MPI::min(finite ? 1 : 0, comm) == 1;
    eps_min = Utilities::MPI::min(eps_min, comm);
    eps_max = Utilities::MPI::max(eps_max, comm);
    d_eps   = Utilities::MPI::max(d_eps, comm);
    d_u     = Utilities::MPI::max(d_u, comm);
    u_max   = Utilities::MPI::max(u_max, comm);
    d_theta   = Utilities::MPI::max(d_theta, comm);
    theta_max = Utilities::MPI::max(theta_max, comm);
    if (prm.convergence_norm == ConvergenceNorm::rms)
      {
        Utilities::MPI::sum(ArrayView<const double>(squares.data(), squares.size()), comm,
                            ArrayView<double>(squares.data(), squares.size()));
        const auto rms = [](const double sum_squares, const double sum_volumes) {
          return sum_volumes > 0. ? std::sqrt(sum_squares / sum_volumes) : 0.;
        };
        d_eps   = rms(squares[0], squares[1]);
        d_u     = rms(squares[2], squares[3]);
        d_theta = rms(squares[4], squares[5]);
      }
    return {finite, eps_min, eps_max, d_eps, d_u, u_max, d_theta, theta_max};
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum
