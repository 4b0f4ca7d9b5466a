#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/rtree.h>
#include <deal.II/numerics/vector_tools.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace fe
  {
    using namespace dealii;
    using time_integration::DofKind;

    namespace
    {
      /// Global coordinates of @p p (z = 0 in 2D).
      template <int dim>
      std::array<double, 3>
      coordinates(const Point<dim> &p)
      {
        return {{p[0], p[1], dim == 3 ? p[dim - 1] : 0.0}};
      }

      /// A VectorField as a deal.II Function with dim components (2D: the
      /// x and y components at z = 0).
      template <int dim>
      class FieldFunction : public Function<dim>
      {
      public:
        explicit FieldFunction(const VectorField &field)
          : Function<dim>(dim)
          , field(field)
        {
        }

        double
        value(const Point<dim> &p, const unsigned int component) const override
        {
          return field(coordinates(p))[component];
        }

        void
        vector_value(const Point<dim> &p, Vector<double> &values) const override
        {
          const std::array<double, 3> u = field(coordinates(p));
          for (unsigned int d = 0; d < dim; ++d)
            values[d] = u[d];
        }

      private:
        const VectorField &field;
      };
    } // namespace

    // ------------------------------------------------ ElasticFarField<dim>

    template <int dim>
    ElasticFarField<dim>::ElasticFarField(const FarFieldSettings &settings,
                                          const MPI_Comm          communicator)
      : FarField(settings, communicator)
      , triangulation(communicator)
      , fe(FE_Q<dim>(settings.degree), dim)
      , dofs(triangulation)
    {
      if (dim == 2 && !settings.plane_strain)
        throw std::invalid_argument(
          "far field: the 2D far field is plane strain only");
      make_mesh();
      assemble();
      set_dof_kinds();
      finish_setup();
    }

    template <int dim>
    void
    ElasticFarField<dim>::assemble()
    {
      dofs.distribute_dofs(fe);
      locally_owned = dofs.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dofs, relevant_dofs);
      const IndexSet &relevant = relevant_dofs;
      constraints.clear();
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dofs, constraints);
      constrain_face_middles();
      constraints.make_consistent_in_parallel(locally_owned,
                                              relevant,
                                              mpi_communicator);
      constraints.close();
      // Every rank that has a DOF b of constrain_face_middles() knows it by
      // its line (make_consistent_in_parallel() brings it to ranks that
      // did not find the middle cell): one entry of weight -1, which no
      // hanging node has.
      middle_constrained.clear();
      for (const auto &line : constraints.get_lines())
        if (line.entries.size() == 1 && line.entries[0].second == -1.0)
          middle_constrained.push_back(line.index);
      std::sort(middle_constrained.begin(), middle_constrained.end());
      // The hanging nodes' weights decide whether the element bound is
      // proven (FarField::element_frequency_bound()). The middle of a
      // sliding face (u_b = -u_a) does not: its condensed mass is exactly
      // m_a + m_b (below), so it adds to the Rayleigh quotient's
      // denominator exactly the mass m_b u_a^2 of its motion.
      for (const auto &line : constraints.get_lines())
        if (!std::binary_search(middle_constrained.begin(),
                                middle_constrained.end(),
                                line.index))
          for (const auto &entry : line.entries)
            if (entry.second < 0.0)
              element_bound_proven = false;
      element_bound_proven
        = Utilities::MPI::min(element_bound_proven ? 1 : 0, mpi_communicator)
          == 1;

      DynamicSparsityPattern dsp(relevant);
      DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
      SparsityTools::distribute_sparsity_pattern(dsp,
                                                 locally_owned,
                                                 mpi_communicator,
                                                 relevant);
      stiffness.reinit(locally_owned, locally_owned, dsp, mpi_communicator);
      for (auto *v : {&displacement, &velocity, &force, &mass})
        v->reinit(locally_owned, mpi_communicator);

      // The lattice's cubic tensor: C_iiii = C11, C_iijj = C12,
      // C_ijij = C44 (i != j), in units of E; in 2D its in-plane part (the
      // plane-strain reduction: eps_zz = eps_xz = eps_yz = 0).
      const std::array<double, 3> c
        = lattice::effective_cubic_stiffness(prm.poissons_ratio);
      SymmetricTensor<4, dim> C;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
        {
          C[i][i][j][j] = prm.youngs_modulus * (i == j ? c[0] : c[1]);
          if (i != j)
            C[i][j][i][j] = prm.youngs_modulus * c[2];
        }
      // 2D: per unit thickness, times the thickness.
      const double thickness = dim == 2 ? prm.thickness : 1.0;

      const QGauss<dim>  quadrature(prm.degree + 1);
      FEValues<dim>      fe_values(map,
                              fe,
                              quadrature,
                              update_values | update_gradients
                                | update_quadrature_points | update_JxW_values);
      const unsigned int n_cell_dofs = fe.n_dofs_per_cell();
      FullMatrix<double> cell_matrix(n_cell_dofs, n_cell_dofs);
      Vector<double>     cell_mass(n_cell_dofs), diagonal(n_cell_dofs);
      std::vector<global_dof_index>        indices(n_cell_dofs);
      std::vector<SymmetricTensor<2, dim>> strain(n_cell_dofs);
      const FEValuesExtractors::Vector     u(0);
      const bool                           hrz = prm.degree > 1;
      // With a damage law: each cell's matrix and the strains of its shape
      // functions at its centre (CellDamage).
      if (!prm.damage.empty())
        cell_damage
          = std::make_unique<CellDamage<dim>>(prm.damage, mpi_communicator);
      FEValues<dim> centre_values(map, fe, QMidpoint<dim>(), update_gradients);
      std::vector<SymmetricTensor<2, dim>> centre_strain(n_cell_dofs);

      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_matrix       = 0;
          cell_mass         = 0;
          diagonal          = 0;
          double cell_total = 0; // weighted mass of one component
          for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            const double w
              = prm.weight ? prm.weight(fe_values.quadrature_point(q)[1]) : 1.0;
            const double dV = w * thickness * fe_values.JxW(q);
            cell_total += prm.density * dV;
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
              strain[i] = fe_values[u].symmetric_gradient(i, q);
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
            {
              const SymmetricTensor<2, dim> stress_i = C * strain[i];
              for (unsigned int j = 0; j < n_cell_dofs; ++j)
                cell_matrix(i, j) += (stress_i * strain[j]) * dV;
              const double N = fe_values.shape_value(i, q);
              cell_mass(i) += prm.density * N * dV; // row sum
              diagonal(i) += prm.density * N * N * dV;
            }
          }
          if (hrz)
          {
            std::array<double, dim> sum{};
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
              sum[fe.system_to_component_index(i).first] += diagonal(i);
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
              cell_mass(i) = diagonal(i) * cell_total
                             / sum[fe.system_to_component_index(i).first];
          }
          // Element eigenvalue bound (Irons): the largest eigenvalue of
          // M^-1 K is at most the largest of M_e^-1 K_e over the cells.
          Eigen::MatrixXd S(n_cell_dofs, n_cell_dofs);
          for (unsigned int i = 0; i < n_cell_dofs; ++i)
            for (unsigned int j = 0; j < n_cell_dofs; ++j)
              S(i, j)
                = cell_matrix(i, j) / std::sqrt(cell_mass(i) * cell_mass(j));
          element_omega2
            = std::max(element_omega2,
                       Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                         S, Eigen::EigenvaluesOnly)
                         .eigenvalues()
                         .maxCoeff());
          cell->get_dof_indices(indices);
          const bool outside_overlap
            = !prm.weight || prm.weight(cell->center()[1]) >= 1.0;
          if (cell_damage || outside_overlap)
          {
            centre_values.reinit(cell);
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
              centre_strain[i] = centre_values[u].symmetric_gradient(i, 0);
          }
          if (outside_overlap)
          {
            far_cell_dofs.insert(far_cell_dofs.end(),
                                 indices.begin(),
                                 indices.end());
            far_cell_strains.insert(far_cell_strains.end(),
                                    centre_strain.begin(),
                                    centre_strain.end());
          }
          if (cell_damage)
          {
            cell_damage->add_cell(indices,
                                  cell_matrix,
                                  centre_strain,
                                  cell->center(),
                                  cell->active_cell_index());
          }
          // The middle b of a sliding face moves as u_b = -u_a: its
          // kinetic energy m_b v_b^2 / 2 = m_b v_a^2 / 2 puts its mass on a
          // with the weight |-1|, so hand C^T the mass with the weight's
          // sign (-1 * -m_b = +m_b).
          if (!middle_constrained.empty())
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
              if (std::binary_search(middle_constrained.begin(),
                                     middle_constrained.end(),
                                     indices[i]))
                cell_mass(i) = -cell_mass(i);
          // Condensed: C^T K_e C and C^T m_e (for Q1 row sums this is the
          // row-sum lumping of the condensed consistent mass, since the
          // hanging-node weights sum to one).
          constraints.distribute_local_to_global(cell_matrix,
                                                 indices,
                                                 stiffness);
          constraints.distribute_local_to_global(cell_mass, indices, mass);
        }
      stiffness.compress(VectorOperation::add);
      mass.compress(VectorOperation::add);
      if (cell_damage)
      {
        elastic_stiffness.copy_from(stiffness);
        cell_damage->finish_setup();
      }
    }

    template <int dim>
    TrilinosWrappers::MPI::Vector
    ElasticFarField<dim>::distributed(
      const TrilinosWrappers::MPI::Vector &owned) const
    {
      TrilinosWrappers::MPI::Vector filled(owned);
      constraints.distribute(filled);
      TrilinosWrappers::MPI::Vector ghosted(locally_owned,
                                            relevant_dofs,
                                            mpi_communicator);
      ghosted = filled;
      return ghosted;
    }

    template <int dim>
    double
    ElasticFarField<dim>::largest_principal_strain() const
    {
      const TrilinosWrappers::MPI::Vector u       = distributed(displacement);
      const unsigned int                  n       = fe.n_dofs_per_cell();
      double                              largest = 0.0;
      for (std::size_t c = 0; c * n < far_cell_dofs.size(); ++c)
      {
        SymmetricTensor<2, dim> eps;
        for (unsigned int i = 0; i < n; ++i)
          eps += u(far_cell_dofs[c * n + i]) * far_cell_strains[c * n + i];
        largest = std::max(largest, eigenvalues(eps)[0]);
      }
      return Utilities::MPI::max(largest, mpi_communicator);
    }

    template <int dim>
    bool
    ElasticFarField<dim>::law_update_due()
    {
      if (!cell_damage || ++law_clock < prm.damage_interval)
        return false;
      law_clock = 0;
      return true;
    }

    template <int dim>
    void
    ElasticFarField<dim>::update_law(
      const TrilinosWrappers::MPI::Vector &before)
    {
      const TrilinosWrappers::MPI::Vector u = distributed(displacement);
      // Apply the damage once some cell's has grown by the tolerance (on
      // any rank).
      const double pending
        = Utilities::MPI::max(cell_damage->update(u), mpi_communicator);
      if (!(pending > 0.0 && pending >= prm.damage_tolerance))
        return;
      damage_work
        += Utilities::MPI::sum(cell_damage->apply(u, distributed(before)),
                               mpi_communicator);
      cell_damage->assemble(elastic_stiffness, stiffness, constraints);
    }

    template <int dim>
    std::size_t
    ElasticFarField<dim>::law_state_size() const
    {
      return cell_damage ? 2 * cell_damage->n_cells() + 2 : 0;
    }

    template <int dim>
    std::vector<double>
    ElasticFarField<dim>::law_state() const
    {
      if (!cell_damage)
        return {};
      std::vector<double> state = cell_damage->state(); // collective
      if (!state.empty())
        state.insert(state.end(),
                     {damage_work, static_cast<double>(law_clock)});
      return state;
    }

    template <int dim>
    void
    ElasticFarField<dim>::set_law_state(const double *state)
    {
      if (!cell_damage)
        return;
      const std::size_t n = 2 * cell_damage->n_cells();
      cell_damage->set_state(state);
      damage_work = state[n];
      law_clock   = static_cast<unsigned int>(state[n + 1]);
      cell_damage->assemble(elastic_stiffness, stiffness, constraints);
    }

    template <int dim>
    void
    ElasticFarField<dim>::set_state(const VectorField &u,
                                    const VectorField &v,
                                    const double       driven_displacement)
    {
      VectorTools::interpolate(map, dofs, FieldFunction<dim>(u), displacement);
      VectorTools::interpolate(map, dofs, FieldFunction<dim>(v), velocity);
      double *x = displacement.begin();
      double *w = velocity.begin();
      for (std::size_t i = 0; i < kinds.size(); ++i)
        if (kinds[i] != DofKind::free)
        {
          w[i] = 0.0;
          x[i] = kinds[i] == DofKind::driven ? driven_displacement : 0.0;
        }
      if (!platens.empty())
      {
        for (Platen &p : platens)
          p.rotation = p.spin = 0.0;
        move_driven_dofs(driven_displacement);
      }
      grip = driven_displacement;
      update_forces();
    }

    template <int dim>
    std::string
    ElasticFarField<dim>::write_vtu(const std::string &directory,
                                    const std::string &basename,
                                    const unsigned int counter) const
    {
      const TrilinosWrappers::MPI::Vector u = distributed(displacement);
      const TrilinosWrappers::MPI::Vector v = distributed(velocity);
      const std::vector<
        DataComponentInterpretation::DataComponentInterpretation>
        vector(dim, DataComponentInterpretation::component_is_part_of_vector);
      DataOut<dim> out;
      out.attach_dof_handler(dofs);
      out.add_data_vector(u,
                          std::vector<std::string>(dim, "displacement"),
                          DataOut<dim>::type_dof_data,
                          vector);
      out.add_data_vector(v,
                          std::vector<std::string>(dim, "velocity"),
                          DataOut<dim>::type_dof_data,
                          vector);
      Vector<float> weight(triangulation.n_active_cells());
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          weight[cell->active_cell_index()]
            = prm.weight ? prm.weight(cell->center()[1]) : 1.0;
      out.add_data_vector(weight, "fe_weight");
      Vector<float> damage_of_cell;
      if (cell_damage)
      {
        damage_of_cell
          = cell_damage->cell_damage(triangulation.n_active_cells());
        out.add_data_vector(damage_of_cell, "damage");
      }
      out.build_patches(map, prm.degree);
      return out.write_vtu_with_pvtu_record(
        directory + "/", basename, counter, mpi_communicator, 4);
    }

    template <int dim>
    std::vector<InterpolationEntry>
    ElasticFarField<dim>::interpolation_at(
      const std::vector<std::array<double, 3>> &points) const
    {
      // Each rank looks for the points in its locally owned cells (deal.II's
      // tree of their bounding boxes, then the inverse mapping); a point on
      // a cell boundary lies in several cells, of which the one with the
      // lowest centre (y, then x) is taken, on every rank and for any
      // partition alike. What a rank finds, as doubles: point, centre y,
      // centre x, number of entries, then (component, DOF, value) each.
      constexpr double      tolerance = 1e-10;
      GridTools::Cache<dim> cache(triangulation, map);
      const auto &tree = cache.get_locally_owned_cell_bounding_boxes_rtree();
      std::vector<global_dof_index> indices(fe.n_dofs_per_cell());
      std::vector<double>           found;
      for (std::size_t k = 0; k < points.size(); ++k)
      {
        Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = points[k][d];
        BoundingBox<dim> box(std::make_pair(p, p));
        box.extend(tolerance * prm.cell_size);
        std::vector<
          std::pair<BoundingBox<dim>,
                    typename Triangulation<dim>::active_cell_iterator>>
          hits;
        tree.query(boost::geometry::index::intersects(box),
                   std::back_inserter(hits));
        typename Triangulation<dim>::active_cell_iterator best;
        Point<dim>                                        best_unit;
        bool                                              any = false;
        for (const auto &hit : hits)
        {
          Point<dim> unit;
          try
          {
            unit = map.transform_real_to_unit_cell(hit.second, p);
          }
          catch (const typename Mapping<dim>::ExcTransformationFailed &)
          {
            continue;
          }
          if (!GeometryInfo<dim>::is_inside_unit_cell(unit, tolerance))
            continue;
          const Point<dim> c = hit.second->center();
          if (!any
              || std::make_pair(c[1], c[0])
                   < std::make_pair(best->center()[1], best->center()[0]))
          {
            best      = hit.second;
            best_unit = unit;
            any       = true;
          }
        }
        if (!any)
          continue;
        const typename DoFHandler<dim>::active_cell_iterator cell(
          &triangulation, best->level(), best->index(), &dofs);
        cell->get_dof_indices(indices);
        found.insert(found.end(),
                     {double(k), best->center()[1], best->center()[0], 0.0});
        const std::size_t count = found.size() - 1;
        auto              add   = [&](const unsigned int     component,
                       const global_dof_index dof,
                       const double           value)
        {
          found.insert(found.end(), {double(component), double(dof), value});
          found[count] += 1.0;
        };
        for (unsigned int i = 0; i < indices.size(); ++i)
        {
          const double value = fe.shape_value(i, best_unit);
          if (value == 0.0)
            continue;
          const unsigned int component = fe.system_to_component_index(i).first;
          if (!constraints.is_constrained(indices[i]))
            add(component, indices[i], value);
          else if (std::binary_search(middle_constrained.begin(),
                                      middle_constrained.end(),
                                      indices[i]))
            // Its weight -1 would break sum_I N_I = 1, on which the
            // bridging's conservation of momentum rests; the coarse face
            // cells of a sliding face lie far from the fine band.
            throw std::logic_error(
              "far field: a bridged point lies in a cell at the held middle "
              "of a sliding face");
          else
            for (const auto &[parent, weight] :
                 *constraints.get_constraint_entries(indices[i]))
              add(component, parent, value * weight);
        }
      }

      // Every rank merges what all found: per point the candidate cell with
      // the lowest centre.
      const std::vector<std::vector<double>> parts
        = Utilities::MPI::all_gather(mpi_communicator, found);
      std::vector<std::pair<const double *, std::size_t>> chosen(points.size(),
                                                                 {nullptr, 0});
      for (const std::vector<double> &part : parts)
        for (std::size_t at = 0; at < part.size();)
        {
          const std::size_t k = static_cast<std::size_t>(part[at]);
          const double     *c = &part[at];
          const std::size_t n = static_cast<std::size_t>(part[at + 3]);
          if (chosen[k].first == nullptr
              || std::make_pair(c[1], c[2])
                   < std::make_pair(chosen[k].first[1], chosen[k].first[2]))
            chosen[k] = {c, n};
          at += 4 + 3 * n;
        }
      std::vector<InterpolationEntry> entries;
      for (std::size_t k = 0; k < points.size(); ++k)
      {
        if (chosen[k].first == nullptr)
          throw std::runtime_error("far field: a bridged lattice node lies "
                                   "outside the finite element mesh");
        const double *e = chosen[k].first + 4;
        for (std::size_t j = 0; j < chosen[k].second; ++j, e += 3)
          entries.push_back({k,
                             static_cast<unsigned int>(e[0]),
                             static_cast<global_dof_index>(e[1]),
                             e[2]});
      }
      return entries;
    }

    template class ElasticFarField<2>;
    template class ElasticFarField<3>;
  } // namespace fe
} // namespace ldemfem
