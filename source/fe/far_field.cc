#include <ldemfem/fe/far_field.h>
#include <ldemfem/time_integration/velocity_verlet.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_index_access.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace fe
  {
    using namespace dealii;
    using time_integration::DofKind;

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
      time_integration::velocity_verlet::first_half_kick_drift(
        n, x, v, f, im, m, h, c, dt, damping_power);
      // The platens' first half kick and drift (with the moments of the
      // present forces), as the nodes'. Their sums are the same on every
      // rank: added after the reduction.
      double platen_damping = 0.0;
      time_integration::velocity_verlet::platens_first_half_kick(
        platens, h, c, dt, platen_damping);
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

      time_integration::velocity_verlet::second_half_kick(
        n,
        v,
        f,
        im,
        m,
        h,
        c,
        time_integration::velocity_verlet::implicit_factor(h, c),
        damping_power);
      time_integration::velocity_verlet::platens_second_half_kick(
        platens, h, c, platen_damping);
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
  } // namespace fe
} // namespace ldemfem
