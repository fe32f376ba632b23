// What the two-fluid solver reports of its state: the diagnostics of
// timeseries.csv and the fields of the snapshots (doc/theory/two_fluid.md).

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/manufactured_solution.h>
#include <flotsam/continuum/two_fluid_solver.h>

#include "discrete_operators.h"

#include <algorithm>
#include <cstdint>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  template <int dim>
  ContinuumDiagnostics
  TwoFluidSolver<dim>::diagnostics() const
  {
    ContinuumDiagnostics result;
    const QGauss<dim>     quad(2);
    const QGauss<dim - 1> face_quad(2);
    FEValues<dim>         fv(mapping, fe_scalar, quad,
                     update_values | update_JxW_values | update_quadrature_points);
    FEValues<dim>         fvv(mapping, fe_velocity, quad, update_values);
    FEFaceValues<dim>     ffv(mapping, fe_scalar, face_quad,
                          update_values | update_JxW_values);
    std::vector<double>         e_q(quad.size()), p_q(face_quad.size());
    std::vector<Tensor<1, dim>> um_q(quad.size());
    const FEValuesExtractors::Vector medium(dim);

    // Width-averaged eps_m in horizontal bins of the finest cell height.
    const double min_h = GridTools::minimal_cell_diameter(tria, mapping) /
                         std::sqrt(double(dim));
    const unsigned int n_bins =
      std::max(1u, static_cast<unsigned int>(std::round(geometry.height / min_h)));
    std::vector<double> bin_eps(n_bins, 0.), bin_volume(n_bins, 0.);

    double mass = 0., eps_volume = 0., eps_speed = 0., inlet_p = 0., inlet_area = 0.;
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_values(eps_m, e_q);
          const typename DoFHandler<dim>::active_cell_iterator vcell(
            &tria, cell->level(), cell->index(), &dof_velocity);
          fvv.reinit(vcell);
          fvv[medium].get_function_values(u, um_q);
          for (unsigned int q = 0; q < quad.size(); ++q)
            {
              const double JxW = fv.JxW(q);
              mass += prm.medium.density * e_q[q] * JxW;
              eps_volume += e_q[q] * JxW;
              eps_speed += e_q[q] * um_q[q].norm() * JxW;
              const unsigned int b = std::min(
                n_bins - 1,
                static_cast<unsigned int>(fv.quadrature_point(q)[dim - 1] /
                                          geometry.height * n_bins));
              bin_eps[b] += e_q[q] * JxW;
              bin_volume[b] += JxW;
            }
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == boundary_id::inlet)
              {
                ffv.reinit(cell, f);
                ffv.get_function_values(p, p_q);
                for (unsigned int q = 0; q < face_quad.size(); ++q)
                  {
                    inlet_p += p_q[q] * ffv.JxW(q);
                    inlet_area += ffv.JxW(q);
                  }
              }
        }
    mass       = Utilities::MPI::sum(mass, comm);
    eps_volume = Utilities::MPI::sum(eps_volume, comm);
    eps_speed  = Utilities::MPI::sum(eps_speed, comm);
    inlet_p    = Utilities::MPI::sum(inlet_p, comm);
    inlet_area = Utilities::MPI::sum(inlet_area, comm);
    Utilities::MPI::sum(ArrayView<const double>(bin_eps), comm,
                        ArrayView<double>(bin_eps));
    Utilities::MPI::sum(ArrayView<const double>(bin_volume), comm,
                        ArrayView<double>(bin_volume));

    result.medium_mass       = mass;
    result.mean_speed_medium = eps_volume > 0. ? eps_speed / eps_volume : 0.;
    result.pressure_drop     = inlet_p / inlet_area - prm.outlet_pressure;

    // Bed surface: where the width-averaged eps_m crosses half the packed
    // value above the highest bin at or above it, interpolated linearly
    // between bin centres (the domain's top if no non-empty bin lies above
    // that one). Searched from the top: heavy particles piled on the
    // distributor leave little room for the medium there (eps_m 0.1 over
    // the bottom bin in case 1 at 24.8 s), and a search from the bottom then
    // put the surface at zero.
    const double threshold = 0.5 * prm.medium.packing_fraction;
    result.bed_height      = 0.;
    bool   any_above       = false; // a non-empty bin above the current one
    double above           = 0.;    // its mean
    double y_above         = geometry.height;
    for (unsigned int b = n_bins; b-- > 0;)
      {
        // Coarse cells leave bins between their quadrature points empty.
        if (bin_volume[b] == 0.)
          continue;
        const double mean = bin_eps[b] / bin_volume[b];
        const double y    = (b + 0.5) * geometry.height / n_bins;
        if (mean >= threshold)
          {
            result.bed_height =
              any_above ?
                y + (y_above - y) * (mean - threshold) / std::max(mean - above, 1e-300) :
                geometry.height;
            break;
          }
        any_above = true;
        above     = mean;
        y_above   = y;
      }

    // Pressure at the bottom centre: the cell owning it evaluates it.
    Point<dim> centre;
    for (unsigned int a = 0; a + 1 < dim; ++a)
      centre[a] = 0.5 * geometry.extent<dim>(a);
    double found = 0., value = 0.;
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned() && cell->at_boundary() &&
          GeometryInfo<dim>::is_inside_unit_cell(
            mapping.transform_real_to_unit_cell(cell, centre), 1e-10))
        {
          const Point<dim> ref = mapping.transform_real_to_unit_cell(cell, centre);
          dealii::Vector<double> local(fe_scalar.n_dofs_per_cell());
          cell->get_dof_values(p, local);
          for (unsigned int i = 0; i < local.size(); ++i)
            value += local[i] * fe_scalar.shape_value(i, ref);
          found = 1.;
          break;
        }
    found = Utilities::MPI::sum(found, comm);
    AssertThrow(found > 0., ExcMessage("no cell holds the bottom centre"));
    value = Utilities::MPI::sum(value, comm);
    result.p_bottom_centre = value / std::max(found, 1.) - prm.outlet_pressure;

    double emin = 1., emax = 0.;
    const auto e = owned_nodes.scalar(eps_m);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      if (!owned_nodes.hanging(k))
        {
          emin = std::min(emin, e[k]);
          emax = std::max(emax, e[k]);
        }
    result.eps_m_min = Utilities::MPI::min(emin, comm);
    result.eps_m_max = Utilities::MPI::max(emax, comm);
    return result;
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::add_fields(DataOut<dim, dim> &data_out) const
  {
    // DataOut keeps a reference, so eps_g lives in the solver.
    Vector owned_g(layout_s->owned_vector());
    for (const auto i : owned_s)
      owned_g(i) = 1. - eps_m(i) - sources.eps_p(i);
    owned_g.compress(VectorOperation::insert);
    gas_fraction_output = layout_s->ghosted_vector();
    assign(gas_fraction_output, owned_g);
    data_out.add_data_vector(dof_scalar, eps_m, "eps_m");
    data_out.add_data_vector(dof_scalar, gas_fraction_output, "eps_g");
    data_out.add_data_vector(dof_scalar, p, "p");
    data_out.add_data_vector(dof_scalar, theta, "theta");
    data_out.add_data_vector(dof_scalar, solid_pressure, "P_m");
    data_out.add_data_vector(dof_scalar, beta_gm, "beta_gm");
    std::vector<std::string> names(2 * dim, "u_g");
    for (unsigned int a = 0; a < dim; ++a)
      names[dim + a] = "u_m";
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
      interpretation(2 * dim, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(dof_velocity, u, names, interpretation);
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum
