#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_index_access.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/rtree.h>
#include <deal.II/numerics/vector_tools.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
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

      /// Sizes growing from @p first by @p growth up to @p max_size until
      /// they cover @p length, then scaled to sum to it exactly.
      std::vector<double>
      growing_steps(const double length,
                    const double first,
                    const double growth,
                    const double max_size)
      {
        std::vector<double> steps;
        if (length <= 1e-12 * first)
          return steps;
        double sum = 0.0, size = first;
        while (sum < length * (1.0 - 1e-12))
        {
          size = std::min(size * growth, max_size);
          steps.push_back(size);
          sum += size;
        }
        // Drop the last cell if the rest is closer to the length without it.
        if (steps.size() > 1 && sum - length > length - (sum - steps.back()))
        {
          sum -= steps.back();
          steps.pop_back();
        }
        for (double &s : steps)
          s *= length / sum;
        return steps;
      }

      /// The x of the middle of a sliding face (FaceSlip::sliding): where
      /// the lattice holds its face in x (loading::apply_fixed_grips(): the
      /// face nodes nearest W/2, the face's nodes being at multiples of the
      /// module h): W/2 if W/h is even, else W/2 - h/2 and W/2 + h/2.
      std::vector<double>
      middle_positions(const FarFieldSettings &prm)
      {
        const long n = std::lround(prm.width / prm.cell_size);
        if (n % 2 == 0)
          return {0.5 * prm.width};
        return {0.5 * (prm.width - prm.cell_size),
                0.5 * (prm.width + prm.cell_size)};
      }

      /// Whether face @p f (0: bottom, 1: top) is gripped and slides with
      /// its middle held (FaceSlip::sliding).
      bool
      pins_middle(const FarFieldSettings &prm, const unsigned int f)
      {
        const FaceLoad load = f == 0 ? prm.bottom : prm.top;
        const FaceSlip slip = f == 0 ? prm.bottom_slip : prm.top_slip;
        return load != FaceLoad::free && slip == FaceSlip::sliding;
      }

      unsigned int
      whole_multiple(const double length, const double unit, const char *what)
      {
        const long n = std::lround(length / unit);
        if (n < 1 || std::abs(n * unit - length) > 1e-9 * unit)
          throw std::invalid_argument(std::string("far field: ") + what
                                      + " must be a whole multiple of the cell "
                                        "size");
        return static_cast<unsigned int>(n);
      }
    } // namespace

    std::vector<double>
    graded_steps(const double y_bottom,
                 const double y_top,
                 const double fine_bottom,
                 const double fine_top,
                 const double cell_size,
                 const double growth,
                 const double max_size)
    {
      if (!(y_bottom <= fine_bottom && fine_bottom < fine_top
            && fine_top <= y_top))
        throw std::invalid_argument(
          "far field: the fine band must lie inside the box");
      const unsigned int n_fine
        = whole_multiple(fine_top - fine_bottom, cell_size, "the fine band");
      std::vector<double> below
        = growing_steps(fine_bottom - y_bottom, cell_size, growth, max_size);
      std::vector<double> steps(below.rbegin(), below.rend());
      steps.insert(steps.end(), n_fine, cell_size);
      const std::vector<double> above
        = growing_steps(y_top - fine_top, cell_size, growth, max_size);
      steps.insert(steps.end(), above.begin(), above.end());
      return steps;
    }

    // ------------------------------------------------------------ FarField

    FarField::FarField(const FarFieldSettings &settings,
                       const MPI_Comm          communicator)
      : prm(settings)
      , mpi_communicator(communicator)
    {
      if (settings.degree < 1 || settings.degree > 2)
        throw std::invalid_argument("far field: degree must be 1 or 2");
      if (!Utilities::MPI::job_supports_mpi())
        throw std::logic_error("far field: MPI must be initialised "
                               "(Utilities::MPI::MPI_InitFinalize)");
    }

    void
    FarField::finish_setup()
    {
      const std::size_t n_local = kinds.size();
      driven_dofs.clear();
      inverse_mass.assign(n_local, 0.0);
      const double *m = mass.begin();
      for (std::size_t i = 0; i < n_local; ++i)
      {
        if (kinds[i] == DofKind::free)
        {
          if (!(m[i] > 0.0))
            throw std::logic_error("far field: non-positive lumped mass");
          inverse_mass[i] = 1.0 / m[i];
        }
        else if (kinds[i] == DofKind::driven)
          driven_dofs.push_back(i);
      }
      driven_force_before.resize(driven_dofs.size());

      // Tilting platens: the unconstrained y-DOFs of a hinged face, their
      // levers about the hinge (W/2, y of the face) and the inertia.
      platens.clear();
      std::vector<std::size_t> platen_of(n_local, no_platen);
      for (unsigned int f = 0; f < 2; ++f)
        if (f == 0 ? prm.bottom_hinged : prm.top_hinged)
        {
          const FaceLoad load = f == 0 ? prm.bottom : prm.top;
          if (load == FaceLoad::free)
            throw std::invalid_argument(
              "far field: a hinged face must be fixed or driven");
          Platen p;
          p.face               = f;
          p.pulled             = load == FaceLoad::driven;
          double local_inertia = 0.0, local_lever = 0.0;
          for (const std::size_t i : face_dofs[f][1])
          {
            const double r = dof_points[i][0] - 0.5 * prm.width;
            p.dofs.push_back(i);
            p.lever.push_back(r);
            local_inertia += m[i] * r * r;
            local_lever  = std::max(local_lever, std::abs(r));
            platen_of[i] = platens.size();
          }
          p.inertia = Utilities::MPI::sum(local_inertia, mpi_communicator);
          p.largest_lever = Utilities::MPI::max(local_lever, mpi_communicator);
          if (!(p.inertia > 0.0))
            throw std::logic_error("far field: a hinged face without mass");
          platens.push_back(std::move(p));
        }
      motions.clear();
      for (const std::size_t i : driven_dofs)
      {
        const std::size_t q = platen_of[i];
        if (q == no_platen)
          motions.push_back({i, 1.0, 0.0, no_platen});
        else
        {
          const Platen     &p = platens[q];
          const std::size_t k
            = std::find(p.dofs.begin(), p.dofs.end(), i) - p.dofs.begin();
          motions.push_back({i, p.pulled ? 1.0 : 0.0, p.lever[k], q});
        }
      }
      order_face_dofs();
      update_forces();
    }

    void
    FarField::update_platen_moments()
    {
      if (platens.empty())
        return;
      const double       *f = force.begin();
      std::vector<double> local(platens.size(), 0.0);
      for (std::size_t q = 0; q < platens.size(); ++q)
        for (std::size_t k = 0; k < platens[q].dofs.size(); ++k)
          local[q] += platens[q].lever[k] * f[platens[q].dofs[k]];
      Utilities::MPI::sum(ArrayView<const double>(local.data(), local.size()),
                          mpi_communicator,
                          ArrayView<double>(local.data(), local.size()));
      for (std::size_t q = 0; q < platens.size(); ++q)
        platens[q].moment = local[q];
    }

    void
    FarField::move_driven_dofs(const double grip_displacement)
    {
      double *x = displacement.begin();
      for (const DrivenMotion &d : motions)
        x[d.dof] = d.platen == no_platen
                     ? grip_displacement
                     : d.factor * grip_displacement
                         + platens[d.platen].rotation * d.lever;
    }

    double
    FarField::platen_frequency_bound() const
    {
      if (platens.empty())
        return 0.0;
      std::vector<std::size_t> columns;
      std::vector<double>      values;
      double                   w2 = 0.0;
      for (const Platen &p : platens)
      {
        double local = 0.0;
        for (std::size_t k = 0; k < p.dofs.size(); ++k)
        {
          stiffness_row(p.dofs[k], columns, values);
          double row = 0.0;
          for (const double v : values)
            row += std::abs(v);
          local += std::abs(p.lever[k]) * row;
        }
        w2 = std::max(w2,
                      p.largest_lever
                        * Utilities::MPI::sum(local, mpi_communicator)
                        / p.inertia);
      }
      return std::sqrt(w2);
    }

    void
    FarField::stiffness_row(const std::size_t         dof,
                            std::vector<std::size_t> &columns,
                            std::vector<double>      &values) const
    {
      // Epetra's own row view: deal.II's row iterators copy the row.
      const Epetra_CrsMatrix &A = stiffness.trilinos_matrix();
      const int row     = A.LRID(static_cast<TrilinosWrappers::types::int_type>(
        locally_owned.nth_index_in_set(dof)));
      int       n       = 0;
      double   *entries = nullptr;
      int      *indices = nullptr;
      A.ExtractMyRowView(row, n, entries, indices);
      columns.resize(n);
      values.assign(entries, entries + n);
      for (int k = 0; k < n; ++k)
        columns[k] = locally_owned.index_within_set(
          TrilinosWrappers::global_column_index(A, indices[k]));
    }

    double
    FarField::gershgorin_frequency_bound() const
    {
      std::vector<std::size_t> columns;
      std::vector<double>      values;
      double                   w2 = 0.0;
      for (std::size_t i = 0; i < kinds.size(); ++i)
        if (kinds[i] == DofKind::free)
        {
          stiffness_row(i, columns, values);
          double sum = 0.0;
          for (const double v : values)
            sum += std::abs(v);
          w2 = std::max(w2, sum * inverse_mass[i]);
        }
      return std::sqrt(Utilities::MPI::max(w2, mpi_communicator));
    }

    double
    FarField::element_frequency_bound() const
    {
      return std::sqrt(Utilities::MPI::max(element_omega2, mpi_communicator));
    }

    double
    FarField::max_frequency_bound() const
    {
      const double nodes
        = element_bound_proven
            ? std::min(gershgorin_frequency_bound(), element_frequency_bound())
            : gershgorin_frequency_bound();
      return platens.empty() ? nodes
                             : std::max(nodes, platen_frequency_bound());
    }

    void
    FarField::set_time_step(const double time_step, const double damping)
    {
      if (!(time_step > 0.0) || !(damping >= 0.0))
        throw std::invalid_argument("time step must be positive and damping "
                                    "non-negative");
      dt            = time_step;
      damping_coeff = damping;
    }

    void
    FarField::update_forces()
    {
      stiffness.vmult(force, displacement);
      force *= -1.0;
      // Constrained rows hold only a diagonal entry: no force there.
      double *f = force.begin();
      for (std::size_t i = 0; i < constrained.size(); ++i)
        if (constrained[i])
          f[i] = 0.0;
      // This rank's part of 1/2 u^T K u, summed over the ranks in
      // energies(): no reduction per step.
      const double *u = displacement.begin();
      elastic_energy  = 0.0;
      for (std::size_t i = 0; i < constrained.size(); ++i)
        elastic_energy -= 0.5 * u[i] * f[i];
      update_platen_moments();
    }

    void
    FarField::step(const double next_displacement)
    {
      const std::size_t n  = kinds.size();
      const double      h  = 0.5 * dt;
      const double      c  = damping_coeff;
      double           *x  = displacement.begin();
      double           *v  = velocity.begin();
      double           *f  = force.begin();
      const double     *im = inverse_mass.data();
      const double     *m  = mass.begin();

      const bool law_due = law_update_due();
      if (law_due)
        displacement_before = displacement;
      double damping_power = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        damping_power += c * m[i] * v[i] * v[i];
        v[i] += h * (f[i] * im[i] - c * v[i]);
        x[i] += dt * v[i];
      }
      // The platens' first half kick and drift (with the moments of the
      // present forces), as the nodes'. Their sums are the same on every
      // rank: added after the reduction.
      double platen_damping = 0.0;
      for (Platen &p : platens)
      {
        platen_damping += c * p.inertia * p.spin * p.spin;
        p.spin += h * (p.moment / p.inertia - c * p.spin);
        p.rotation += dt * p.spin;
      }
      for (std::size_t k = 0; k < driven_dofs.size(); ++k)
        driven_force_before[k] = f[driven_dofs[k]];
      if (platens.empty())
        for (std::size_t k = 0; k < driven_dofs.size(); ++k)
          x[driven_dofs[k]] = next_displacement;
      else
        move_driven_dofs(next_displacement);

      if (law_due)
        update_law(displacement_before);
      update_forces();
      f = force.begin();

      // The grip's work: on a platen only the part a dU of the motion (the
      // part r dtheta is the work of the moment on the platen, which its
      // kinetic energy takes).
      const double du = next_displacement - grip;
      double       dw = 0.0;
      for (std::size_t k = 0; k < driven_dofs.size(); ++k)
        if (motions[k].platen == no_platen)
          dw -= 0.5 * (driven_force_before[k] + f[driven_dofs[k]]) * du;
        else
          dw -= 0.5 * (driven_force_before[k] + f[driven_dofs[k]])
                * motions[k].factor * du;

      const double implicit = 1.0 / (1.0 + h * c);
      for (std::size_t i = 0; i < n; ++i)
      {
        v[i] = (v[i] + h * f[i] * im[i]) * implicit;
        damping_power += c * m[i] * v[i] * v[i];
      }
      for (Platen &p : platens)
      {
        p.spin = (p.spin + h * p.moment / p.inertia) * implicit;
        platen_damping += c * p.inertia * p.spin * p.spin;
      }
      // One reduction of the two sums.
      std::array<double, 2> sums{{dw, damping_power}};
      Utilities::MPI::sum(ArrayView<const double>(sums.data(), 2),
                          mpi_communicator,
                          ArrayView<double>(sums.data(), 2));
      external_work += sums[0];
      damping_work += h * sums[1];
      if (!platens.empty())
        damping_work += h * platen_damping;
      grip = next_displacement;
      current_time += dt;
    }

    const std::vector<std::size_t> &
    FarField::checkpoint_order() const
    {
      if (checkpoint_places_ready)
        return checkpoint_places;
      // Keys of (component, x, y, z), the coordinates on a grid of 1e-6
      // cell sizes so that a support point computed from another cell on
      // another partition gives the same key.
      using Key          = std::array<std::int64_t, 4>;
      const double     q = 1e-6 * prm.cell_size;
      std::vector<Key> local(kinds.size());
      for (std::size_t i = 0; i < local.size(); ++i)
        local[i] = {{components[i],
                     std::llround(dof_points[i][0] / q),
                     std::llround(dof_points[i][1] / q),
                     std::llround(dof_points[i][2] / q)}};
      std::vector<Key> all;
      for (const auto &part :
           Utilities::MPI::all_gather(mpi_communicator, local))
        all.insert(all.end(), part.begin(), part.end());
      std::sort(all.begin(), all.end());
      if (std::adjacent_find(all.begin(), all.end()) != all.end())
        throw std::logic_error("far field: two DOFs of one component share "
                               "a support point");
      checkpoint_places.resize(local.size());
      for (std::size_t i = 0; i < local.size(); ++i)
        checkpoint_places[i]
          = std::lower_bound(all.begin(), all.end(), local[i]) - all.begin();
      checkpoint_places_ready = true;
      return checkpoint_places;
    }

    std::vector<double>
    FarField::checkpoint_state() const
    {
      // (place, u, v, f) of every owned DOF to the first rank.
      const std::vector<std::size_t> &place = checkpoint_order();
      const std::vector<double>       law   = law_state(); // collective
      const std::size_t               n     = place.size();
      std::vector<double>             mine;
      mine.reserve(4 * n);
      for (std::size_t i = 0; i < n; ++i)
        mine.insert(mine.end(),
                    {static_cast<double>(place[i]),
                     displacement.begin()[i],
                     velocity.begin()[i],
                     force.begin()[i]});
      const auto parts = Utilities::MPI::gather(mpi_communicator, mine, 0);
      if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
        return {};
      const std::size_t   n_all = n_dofs();
      std::vector<double> state(3 * n_all);
      for (const auto &part : parts)
        for (std::size_t k = 0; k < part.size(); k += 4)
        {
          const auto p         = static_cast<std::size_t>(part[k]);
          state[p]             = part[k + 1];
          state[n_all + p]     = part[k + 2];
          state[2 * n_all + p] = part[k + 3];
        }
      state.insert(state.end(),
                   {current_time, grip, external_work, damping_work});
      for (const Platen &p : platens)
        state.insert(state.end(), {p.rotation, p.spin, p.moment});
      state.insert(state.end(), law.begin(), law.end());
      return state;
    }

    void
    FarField::restore_checkpoint_state(const std::vector<double> &state)
    {
      const std::vector<std::size_t> &place = checkpoint_order();
      const std::size_t               n_all = n_dofs();
      const std::size_t               n_expected
        = 3 * n_all + 4 + 3 * platens.size() + law_state_size();
      if (state.size() != n_expected)
        throw std::invalid_argument(
          "far field state of " + std::to_string(state.size())
          + " values, expected " + std::to_string(n_expected));
      // The law first: update_forces() below uses its stiffness.
      set_law_state(state.data() + 3 * n_all + 4 + 3 * platens.size());
      double *u = displacement.begin();
      double *v = velocity.begin();
      for (std::size_t i = 0; i < place.size(); ++i)
      {
        u[i] = state[place[i]];
        v[i] = state[n_all + place[i]];
      }
      update_forces();
      double *f = force.begin();
      for (std::size_t i = 0; i < place.size(); ++i)
        f[i] = state[2 * n_all + place[i]];
      current_time  = state[3 * n_all];
      grip          = state[3 * n_all + 1];
      external_work = state[3 * n_all + 2];
      damping_work  = state[3 * n_all + 3];
      for (std::size_t q = 0; q < platens.size(); ++q)
      {
        platens[q].rotation = state[3 * n_all + 4 + 3 * q];
        platens[q].spin     = state[3 * n_all + 5 + 3 * q];
        platens[q].moment   = state[3 * n_all + 6 + 3 * q];
      }
    }

    void
    FarField::order_face_dofs()
    {
      // The keys of every rank's face DOFs, once; face_force() then gathers
      // the values only and adds them in the order of the keys.
      for (unsigned int f = 0; f < 2; ++f)
        for (unsigned int d = 0; d < 3; ++d)
        {
          const auto parts
            = Utilities::MPI::all_gather(mpi_communicator, face_dof_keys[f][d]);
          std::vector<std::array<double, 2>> keys;
          FaceGather                        &g = face_gather[f][d];
          g.count.clear();
          g.first.clear();
          for (const auto &part : parts)
          {
            g.first.push_back(static_cast<int>(keys.size()));
            g.count.push_back(static_cast<int>(part.size()));
            keys.insert(keys.end(), part.begin(), part.end());
          }
          g.order.resize(keys.size());
          for (std::size_t k = 0; k < keys.size(); ++k)
            g.order[k] = k;
          std::sort(g.order.begin(),
                    g.order.end(),
                    [&](const std::size_t a, const std::size_t b)
                    { return keys[a] < keys[b]; });
          g.values.resize(keys.size());
        }
    }

    double
    FarField::face_force(const Face face, const unsigned int component) const
    {
      // Added in the order of the DOFs' positions on the face, whichever
      // rank owns them: the same order on any number of ranks.
      const unsigned int  f     = face == Face::bottom ? 0 : 1;
      const double       *v     = force.begin();
      FaceGather         &g     = face_gather[f][component];
      const auto         &local = face_dofs[f][component];
      std::vector<double> mine(local.size());
      for (std::size_t k = 0; k < local.size(); ++k)
        mine[k] = v[local[k]];
      if (g.count.size() > 1)
        MPI_Allgatherv(mine.data(),
                       static_cast<int>(mine.size()),
                       MPI_DOUBLE,
                       g.values.data(),
                       g.count.data(),
                       g.first.data(),
                       MPI_DOUBLE,
                       mpi_communicator);
      else
        g.values = mine;
      double sum = 0.0;
      for (const std::size_t k : g.order)
        sum += g.values[k];
      return sum;
    }

    time_integration::Energies
    FarField::energies() const
    {
      time_integration::Energies e;
      e.external_work = external_work;
      e.damping       = damping_work;
      e.fracture      = damage_work;
      e.elastic       = Utilities::MPI::sum(elastic_energy, mpi_communicator);
      const double *m = mass.begin();
      const double *v = velocity.begin();
      double        k = 0.0;
      for (std::size_t i = 0; i < kinds.size(); ++i)
        k += 0.5 * m[i] * v[i] * v[i];
      e.kinetic = Utilities::MPI::sum(k, mpi_communicator);
      for (const Platen &p : platens)
        e.kinetic += 0.5 * p.inertia * p.spin * p.spin;
      return e;
    }

    std::array<double, 3>
    FarField::momentum() const
    {
      std::array<double, 3> p{{0, 0, 0}};
      const double         *m = mass.begin();
      const double         *v = velocity.begin();
      for (std::size_t i = 0; i < kinds.size(); ++i)
        p[components[i]] += m[i] * v[i];
      for (double &x : p)
        x = Utilities::MPI::sum(x, mpi_communicator);
      return p;
    }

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

    template <>
    void
    ElasticFarField<3>::make_mesh()
    {
      const double       h   = prm.cell_size;
      const unsigned int n_x = whole_multiple(prm.width, h, "the width");
      const unsigned int n_z
        = whole_multiple(prm.thickness, h, "the thickness");
      const double max_size
        = prm.max_cell_size > 0 ? prm.max_cell_size : 8.0 * h;
      std::vector<std::vector<double>> steps(3);
      steps[0].assign(n_x, prm.width / n_x);
      steps[1] = graded_steps(prm.y_bottom,
                              prm.y_top,
                              prm.fine_bottom,
                              prm.fine_top,
                              h,
                              std::max(prm.growth, 1.0),
                              std::max(max_size, h));
      steps[2].assign(n_z, prm.thickness / n_z);
      // Colorized boundary ids: 0, 1 at x = 0, W; 2, 3 at y = y_b, y_t;
      // 4, 5 at z = 0, T.
      GridGenerator::subdivided_hyper_rectangle(
        triangulation,
        steps,
        Point<3>(0.0, prm.y_bottom, 0.0),
        Point<3>(prm.width, prm.y_top, prm.thickness),
        true);
    }

    template <>
    void
    ElasticFarField<2>::make_mesh()
    {
      const double       h   = prm.cell_size;
      const unsigned int n_x = whole_multiple(prm.width, h, "the width");
      const double       H   = prm.y_top - prm.y_bottom;
      const unsigned int n_H = whole_multiple(H, h, "the height");
      if (!(prm.y_bottom <= prm.fine_bottom && prm.fine_bottom < prm.fine_top
            && prm.fine_top <= prm.y_top))
        throw std::invalid_argument(
          "far field: the fine band must lie inside the box");
      const bool fine_at_top
        = prm.y_top - prm.fine_top < prm.fine_bottom - prm.y_bottom;
      if (std::min(prm.y_top - prm.fine_top, prm.fine_bottom - prm.y_bottom)
          > 1e-9 * h)
        throw std::invalid_argument(
          "far field: in 2D the fine band must touch the top or the bottom");
      const unsigned int n_fine
        = whole_multiple(prm.fine_top - prm.fine_bottom, h, "the fine band");
      // Coarse cells of 2^k h: the largest power of two not above the
      // largest cell size that divides the width and leaves the rows over
      // the fine band whole.
      const double max_size
        = prm.max_cell_size > 0 ? prm.max_cell_size : 8.0 * h;
      unsigned int k = 0;
      while ((2u << k) * h <= max_size * (1 + 1e-12) && n_x % (2u << k) == 0
             && ((n_fine + (2u << k) - 1) / (2u << k)) * (2u << k) <= n_H)
        ++k;
      const unsigned int c = 1u << k; // coarse cell size in units of h
      // Rows of c from the fine end; what is left (less than c) goes to
      // the last row (or is a row of its own if it is the only one).
      std::vector<double> rows;
      unsigned int        left = n_H;
      while (left >= c)
      {
        rows.push_back(c * h);
        left -= c;
      }
      if (left > 0)
      {
        if (rows.size() > (n_fine + c - 1) / c)
          rows.back() += left * h;
        else
          rows.push_back(left * h);
      }
      // rows are listed from the fine end; steps go from y_bottom up.
      std::vector<double> ordered = rows;
      if (fine_at_top)
        std::reverse(ordered.begin(), ordered.end());
      std::vector<std::vector<double>> steps(2);
      steps[0].assign(n_x / c, c * h);
      steps[1] = ordered;
      // Colorized boundary ids: 0, 1 at x = 0, W; 2, 3 at y = y_b, y_t.
      GridGenerator::subdivided_hyper_rectangle(triangulation,
                                                steps,
                                                Point<2>(0.0, prm.y_bottom),
                                                Point<2>(prm.width, prm.y_top),
                                                true);
      // Refine a cell of size s while its distance in y from the fine band
      // is below 2 s: cells of h over the band and two more h beyond it,
      // then each size over (at least) two cells.
      for (unsigned int level = 0; level < k; ++level)
      {
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
          {
            const double s    = cell->extent_in_direction(0);
            const double y_lo = cell->vertex(0)[1];
            const double y_hi = cell->vertex(3)[1];
            const double distance
              = std::max({0.0, prm.fine_bottom - y_hi, y_lo - prm.fine_top});
            if (s > 1.5 * h && distance < 2.0 * s - 1e-9 * h)
              cell->set_refine_flag();
          }
        triangulation.execute_coarsening_and_refinement();
      }
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned()
            && cell->vertex(3)[1] > prm.fine_bottom + 1e-9 * h
            && cell->vertex(0)[1] < prm.fine_top - 1e-9 * h
            && (std::abs(cell->extent_in_direction(0) - h) > 1e-9 * h
                || std::abs(cell->extent_in_direction(1) - h) > 1e-9 * h))
          throw std::logic_error("far field: a cell over the fine band is "
                                 "not of the cell size");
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
    ElasticFarField<dim>::constrain_face_middles()
    {
      const double                  tol = 1e-9 * prm.cell_size;
      std::vector<global_dof_index> indices(fe.n_dofs_per_cell());
      for (unsigned int f = 0; f < 2; ++f)
      {
        if (!pins_middle(prm, f))
          continue;
        const types::boundary_id id = f == 0 ? 2 : 3;
        for (const double x_m : middle_positions(prm))
          for (const auto &cell : dofs.active_cell_iterators())
            if (!cell->is_artificial())
              for (const unsigned int face : cell->face_indices())
                if (cell->face(face)->at_boundary()
                    && cell->face(face)->boundary_id() == id)
                {
                  double x_lo = cell->face(face)->vertex(0)[0], x_hi = x_lo;
                  for (const unsigned int v :
                       cell->face(face)->vertex_indices())
                  {
                    x_lo = std::min(x_lo, cell->face(face)->vertex(v)[0]);
                    x_hi = std::max(x_hi, cell->face(face)->vertex(v)[0]);
                  }
                  if (!(x_m > x_lo + tol && x_m < x_hi - tol))
                    continue;
                  // x_m inside this face: its x-DOFs on the face, by x.
                  cell->get_dof_indices(indices);
                  std::vector<std::pair<double, global_dof_index>> on_face;
                  for (unsigned int i = 0; i < indices.size(); ++i)
                    if (fe.system_to_component_index(i).first == 0
                        && fe.has_support_on_face(i, face))
                      on_face.emplace_back(map.transform_unit_to_real_cell(
                                             cell, fe.unit_support_point(i))[0],
                                           indices[i]);
                  std::sort(on_face.begin(), on_face.end());
                  bool is_node = false;
                  for (const auto &[x, g] : on_face)
                    is_node = is_node || std::abs(x - x_m) < tol;
                  if (is_node) // held by its DOF kind (set_dof_kinds())
                    continue;
                  // Only 2D Q1 gets here, with x_m the midpoint of the
                  // edge (FaceSlip::sliding); anything else is a bug.
                  if (on_face.size() != 2
                      || std::abs(on_face[0].first + on_face[1].first
                                  - 2.0 * x_m)
                           > tol)
                    throw std::logic_error(
                      "far field: the middle of a sliding face is neither a "
                      "node nor the midpoint of a face edge");
                  const global_dof_index a = on_face[0].second,
                                         b = on_face[1].second;
                  if (!constraints.is_constrained(b))
                  {
                    constraints.add_line(b);
                    constraints.add_entry(b, a, -1.0);
                  }
                }
      }
    }

    template <int dim>
    void
    ElasticFarField<dim>::set_dof_kinds()
    {
      const std::size_t n_local = locally_owned.n_elements();
      kinds.assign(n_local, DofKind::free);
      constrained.assign(n_local, false);
      for (std::size_t i = 0; i < n_local; ++i)
        constrained[i]
          = constraints.is_constrained(locally_owned.nth_index_in_set(i));
      // The DoFTools functions return locally relevant DOFs on several
      // ranks: mark the owned ones.
      auto mark = [&](const IndexSet &set, const DofKind kind)
      {
        for (const global_dof_index g : set)
          if (locally_owned.is_element(g))
            kinds[locally_owned.index_within_set(g)] = kind;
      };
      auto mask = [](const unsigned int component)
      {
        std::vector<bool> m(dim, false);
        m[component] = true;
        return ComponentMask(m);
      };

      if (dim == 3 && prm.plane_strain)
        mark(DoFTools::extract_dofs(dofs, mask(dim - 1)), DofKind::fixed);
      if (prm.lateral_rollers)
        mark(DoFTools::extract_boundary_dofs(dofs, mask(0), {0, 1}),
             DofKind::fixed);
      std::map<global_dof_index, Point<dim>> support;
      DoFTools::map_dofs_to_support_points(map, dofs, support);
      dof_points.assign(n_local, {{0.0, 0.0, 0.0}});
      for (std::size_t i = 0; i < n_local; ++i)
      {
        const Point<dim> &x = support.at(locally_owned.nth_index_in_set(i));
        for (unsigned int d = 0; d < dim; ++d)
          dof_points[i][d] = x[d];
      }
      for (unsigned int f = 0; f < 2; ++f)
      {
        const types::boundary_id id   = f == 0 ? 2 : 3;
        const FaceLoad           load = f == 0 ? prm.bottom : prm.top;
        const FaceSlip           slip = f == 0 ? prm.bottom_slip : prm.top_slip;
        for (unsigned int d = 0; d < 3; ++d)
        {
          face_dofs[f][d].clear();
          face_dof_keys[f][d].clear();
        }
        for (unsigned int d = 0; d < dim; ++d)
        {
          const IndexSet set
            = DoFTools::extract_boundary_dofs(dofs, mask(d), {id});
          for (const global_dof_index g : set)
            if (locally_owned.is_element(g))
            {
              const std::size_t i = locally_owned.index_within_set(g);
              if (!constrained[i])
              {
                const Point<dim> &x = support.at(g);
                face_dofs[f][d].push_back(i);
                face_dof_keys[f][d].push_back({{x[0], x[dim - 1]}});
              }
            }
          if (load == FaceLoad::free)
            continue;
          const bool hinged = f == 0 ? prm.bottom_hinged : prm.top_hinged;
          if (d == 1)
            mark(set,
                 load == FaceLoad::driven || hinged ? DofKind::driven
                                                    : DofKind::fixed);
          else if (d != 0 || slip == FaceSlip::clamped)
            mark(set, DofKind::fixed);
          else if (slip == FaceSlip::sliding)
          {
            // x held at the middle only where it is a node (else it is
            // the constraint of constrain_face_middles()).
            const std::vector<double> middle = middle_positions(prm);
            for (const global_dof_index g : set)
              if (locally_owned.is_element(g))
              {
                const std::size_t i = locally_owned.index_within_set(g);
                for (const double x_m : middle)
                  if (std::abs(dof_points[i][0] - x_m) < 1e-9 * prm.cell_size)
                    kinds[i] = DofKind::fixed;
              }
          }
        }
      }
      // Hanging nodes follow their parents: never moved by the step.
      for (std::size_t i = 0; i < n_local; ++i)
        if (constrained[i])
          kinds[i] = DofKind::fixed;

      // Every owned DOF lies on a locally owned or a ghost cell.
      components.assign(n_local, 0);
      std::vector<global_dof_index> indices(fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            if (locally_owned.is_element(indices[i]))
              components[locally_owned.index_within_set(indices[i])]
                = fe.system_to_component_index(i).first;
        }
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
