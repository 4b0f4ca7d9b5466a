#include <ldemfem/coupling/hybrid_model_impl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace coupling
  {
    using time_integration::DofKind;
    using time_integration::Energies;

    namespace
    {
      Energies &
      operator+=(Energies &a, const Energies &b)
      {
        a.external_work += b.external_work;
        a.elastic += b.elastic;
        a.kinetic += b.kinetic;
        a.damping += b.damping;
        a.fracture += b.fracture;
        return a;
      }
    } // namespace

    std::vector<double> &
    HybridModel::Impl::gather_columns(
      const unsigned int                           o,
      const dealii::TrilinosWrappers::MPI::Vector &values)
    {
      std::vector<double> &out = column_values[o];
      out.assign(columns[o].size(), 0.0);
      const double *v = values.begin();
      for (const auto &[k, i] : owned_columns[o])
        out[k] = v[i];
      if (distributed())
        dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(out),
                                    mpi_communicator,
                                    dealii::ArrayView<double>(out));
      return out;
    }

    void
    HybridModel::Impl::gather_state()
    {
      const unsigned int rank
        = dealii::Utilities::MPI::this_mpi_process(mpi_communicator);
      send_buffer.clear();
      for (unsigned int o = 0; o < 2; ++o)
      {
        const double *v = far[o]->velocity.begin();
        const double *x = far[o]->displacement.begin();
        for (const auto &[k, i] : owned_columns[o])
          send_buffer.insert(send_buffer.end(), {v[i], x[i]});
      }
      for (std::size_t b = bridged_by_rank[rank][0];
           b < bridged_by_rank[rank][1];
           ++b)
      {
        const std::size_t n = all_bridged[b];
        send_buffer.insert(send_buffer.end(),
                           dyn.position.begin() + 3 * n,
                           dyn.position.begin() + 3 * n + 3);
        send_buffer.insert(send_buffer.end(),
                           dyn.velocity.begin() + 3 * n,
                           dyn.velocity.begin() + 3 * n + 3);
      }
      if (distributed())
        MPI_Allgatherv(send_buffer.data(),
                       static_cast<int>(send_buffer.size()),
                       MPI_DOUBLE,
                       receive_buffer.data(),
                       gather_count.data(),
                       gather_first.data(),
                       MPI_DOUBLE,
                       mpi_communicator);
      else
        receive_buffer = send_buffer;
      const double *in = receive_buffer.data();
      for (std::size_t r = 0; r + 1 < columns_first.size(); ++r)
      {
        for (std::size_t j = columns_first[r]; j < columns_first[r + 1]; ++j)
        {
          const auto [o, k]         = columns_by_rank[j];
          column_velocity[o][k]     = *in++;
          column_displacement[o][k] = *in++;
        }
        for (std::size_t b = bridged_by_rank[r][0]; b < bridged_by_rank[r][1];
             ++b)
        {
          const std::size_t n = all_bridged[b];
          for (unsigned int d = 0; d < 3; ++d)
            dyn.position[3 * n + d] = *in++;
          for (unsigned int d = 0; d < 3; ++d)
            dyn.velocity[3 * n + d] = *in++;
        }
      }
    }

    void
    HybridModel::Impl::solve_multipliers()
    {
      const unsigned int n_ranks
        = dealii::Utilities::MPI::n_mpi_processes(mpi_communicator);
      const unsigned int rank
        = dealii::Utilities::MPI::this_mpi_process(mpi_communicator);
      if (multipliers_count.empty())
      {
        const int n0 = static_cast<int>(constraint[0]->n_constraints());
        const int n1 = static_cast<int>(constraint[1]->n_constraints());
        multipliers.assign(n0 + n1, 0.0);
        multipliers_first = {{0, n0}};
        multipliers_count.assign(n_ranks, 0);
        multipliers_offset.assign(n_ranks, n0);
        multipliers_count[0] += n0;
        multipliers_count[n_ranks - 1] += n1;
        multipliers_offset[0] = 0;
      }
      for (unsigned int o = 0; o < 2; ++o)
        if (rank == (o == 0 ? 0 : n_ranks - 1))
          constraint[o]->multipliers(dyn.velocity.data(),
                                     column_velocity[o].data(),
                                     multipliers.data() + multipliers_first[o]);
      if (n_ranks > 1)
        MPI_Allgatherv(MPI_IN_PLACE,
                       0,
                       MPI_DATATYPE_NULL,
                       multipliers.data(),
                       multipliers_count.data(),
                       multipliers_offset.data(),
                       MPI_DOUBLE,
                       mpi_communicator);
    }

    const HybridGeometry &
    HybridModel::geometry() const
    {
      return impl->geom;
    }

    double
    HybridModel::max_frequency_bound() const
    {
      return std::max({impl->dyn.max_frequency_bound(),
                       impl->far[0]->max_frequency_bound(),
                       impl->far[1]->max_frequency_bound()});
    }

    void
    HybridModel::set_time_step(const double time_step, const double damping)
    {
      impl->dyn.set_time_step(time_step, damping);
      impl->damping = damping;
      for (auto &f : impl->far)
        f->set_time_step(time_step, damping);
    }

    void
    HybridModel::step(const double next_displacement)
    {
      using Clock   = std::chrono::steady_clock;
      const auto t0 = Clock::now();
      impl->dyn.step(0.0); // no driven DOFs on the lattice
      const auto t1 = Clock::now();
      impl->far[0]->step(0.0);
      impl->far[1]->step(next_displacement);
      const auto t2 = Clock::now();
      impl->correction_energy += correct_velocities();
      impl->constrain_forces();
      const auto                          t3      = Clock::now();
      const std::chrono::duration<double> lattice = t1 - t0, fe = t2 - t1,
                                          coupling = t3 - t2;
      impl->seconds[0] += lattice.count();
      impl->seconds[1] += fe.count();
      impl->seconds[2] += coupling.count();
    }

    std::array<double, 3>
    HybridModel::step_seconds() const
    {
      return impl->seconds;
    }

    void
    HybridModel::Impl::constrain_forces()
    {
      // Every rank does the whole sum and adds the forces on its DOFs (the
      // positions are current everywhere: gather_state()).
      for (unsigned int o = 0; o < 2; ++o)
      {
        constraint_work
          += constraint[o]->constraint_work(dyn.position.data(),
                                            column_displacement[o].data());
        std::vector<double> &f = column_values[o];
        std::fill(f.begin(), f.end(), 0.0);
        constraint[o]->add_constraint_forces(dyn.force.data(), f.data());
        double *force = far[o]->force.begin();
        for (const auto &[k, i] : owned_columns[o])
          force[i] += f[k];
      }
    }

    double
    HybridModel::correct_velocities()
    {
      // The impulse of a force F in the damped second half kick is
      // h F / (1 + h c).
      const double h       = 0.5 * impl->dyn.time_step();
      const double c       = impl->damping;
      const double per     = h > 0 ? (1.0 + h * c) / h : 0.0;
      double       removed = 0.0;
      // Every rank has the same data; the first rank solves the lower
      // overlap's multipliers, the last the upper's, and every rank applies
      // both (the same numbers everywhere) to what it owns.
      impl->gather_state();
      impl->solve_multipliers();
      for (unsigned int o = 0; o < 2; ++o)
      {
        std::vector<double>        &v = impl->column_velocity[o];
        const std::array<double, 2> r
          = impl->constraint[o]->apply(impl->multipliers.data()
                                         + impl->multipliers_first[o],
                                       impl->dyn.velocity.data(),
                                       v.data(),
                                       per);
        double *fe_velocity = impl->far[o]->velocity.begin();
        for (const auto &[k, i] : impl->owned_columns[o])
          fe_velocity[i] = v[k];
        removed += r[0] + r[1];
        // The steps counted the damping of the second half kick with the
        // trial velocities, h c m v*^2; with the constraint force in that
        // kick it acts on the corrected ones: add h c m (v^2 - v*^2) =
        // -2 h c (kinetic energy removed).
        impl->damping_correction[0] -= 2.0 * h * c * r[0];
        impl->damping_correction[1] -= 2.0 * h * c * r[1];
      }
      return removed;
    }

    double
    HybridModel::lower_support_force() const
    {
      return impl->far[0]->face_force(fe::Face::bottom, 1);
    }

    double
    HybridModel::upper_grip_force() const
    {
      return impl->far[1]->face_force(fe::Face::top, 1);
    }

    HybridEnergies
    HybridModel::energy_parts() const
    {
      HybridEnergies e;
      e.lattice = impl->dyn.energies();
      e.fe      = impl->far[0]->energies();
      e.fe += impl->far[1]->energies();
      e.lattice.damping += impl->damping_correction[0];
      e.fe.damping += impl->damping_correction[1];
      e.coupling = -impl->constraint_work;
      return e;
    }

    Energies
    HybridModel::energies() const
    {
      const HybridEnergies parts = energy_parts();
      Energies             e     = parts.lattice;
      e += parts.fe;
      e.damping += parts.coupling;
      return e;
    }

    std::array<std::string, 2>
    HybridModel::write_fe_fields(const std::string &directory,
                                 const unsigned int counter) const
    {
      return {{impl->far[0]->write_vtu(directory, "fe_lower", counter),
               impl->far[1]->write_vtu(directory, "fe_upper", counter)}};
    }

    void
    HybridModel::save_state(
      std::map<std::string, std::vector<double>> &reals) const
    {
      const Impl         &d     = *impl;
      std::vector<double> lower = d.far[0]->checkpoint_state();
      std::vector<double> upper = d.far[1]->checkpoint_state();
      if (dealii::Utilities::MPI::this_mpi_process(d.mpi_communicator) != 0)
        return;
      std::vector<double> coupling{d.constraint_work,
                                   d.correction_energy,
                                   d.damping_correction[0],
                                   d.damping_correction[1]};
      for (unsigned int o = 0; o < 2; ++o)
      {
        const std::vector<double> s = d.constraint[o]->state();
        coupling.push_back(static_cast<double>(s.size()));
        coupling.insert(coupling.end(), s.begin(), s.end());
      }
      reals["fe_lower"] = std::move(lower);
      reals["fe_upper"] = std::move(upper);
      reals["hybrid"]   = std::move(coupling);
    }

    void
    HybridModel::restore_state(
      const std::map<std::string, std::vector<double>> &reals)
    {
      Impl      &d = *impl;
      const auto entry
        = [&](const std::string &name) -> const std::vector<double> &
      {
        const auto it = reals.find(name);
        if (it == reals.end())
          throw std::invalid_argument("it has no " + name + " entry");
        return it->second;
      };
      for (unsigned int o = 0; o < 2; ++o)
      {
        const std::string name = o == 0 ? "fe_lower" : "fe_upper";
        try
        {
          d.far[o]->restore_checkpoint_state(entry(name));
        }
        catch (const std::invalid_argument &e)
        {
          throw std::invalid_argument(name + ": " + e.what());
        }
      }
      const std::vector<double> &c    = entry("hybrid");
      std::size_t                next = 4;
      try
      {
        if (c.size() < next)
          throw std::invalid_argument("too short");
        for (unsigned int o = 0; o < 2; ++o)
        {
          const std::size_t n
            = next < c.size() ? static_cast<std::size_t>(c[next]) : 0;
          if (next + 1 + n > c.size())
            throw std::invalid_argument("too short");
          d.constraint[o]->set_state(
            std::vector<double>(c.begin() + next + 1,
                                c.begin() + next + 1 + n));
          next += 1 + n;
        }
        if (next != c.size())
          throw std::invalid_argument("too long");
      }
      catch (const std::invalid_argument &e)
      {
        throw std::invalid_argument(std::string("hybrid: ") + e.what());
      }
      d.constraint_work       = c[0];
      d.correction_energy     = c[1];
      d.damping_correction[0] = c[2];
      d.damping_correction[1] = c[3];
    }

    std::size_t
    HybridModel::n_fe_cells() const
    {
      return impl->far[0]->n_cells() + impl->far[1]->n_cells();
    }

    std::size_t
    HybridModel::n_fe_dofs() const
    {
      return impl->far[0]->n_dofs() + impl->far[1]->n_dofs();
    }

    std::size_t
    HybridModel::n_bridged_nodes() const
    {
      return impl->bridged[0].size() + impl->bridged[1].size();
    }

    void
    HybridModel::set_state(const VectorField &u,
                           const VectorField &v,
                           const double       grip)
    {
      time_integration::LatticeDynamics &dyn = impl->dyn;
      const std::vector<double>         &X   = dyn.lattice.reference_position;
      for (std::size_t n = 0; n < dyn.lattice.n_nodes(); ++n)
      {
        const std::array<double, 3> x  = impl->node_position(n);
        const std::array<double, 3> un = u(x), vn = v(x);
        for (unsigned int d = 0; d < 3; ++d)
        {
          const std::size_t i    = 3 * n + d;
          const bool        free = dyn.dof_kind(i) == DofKind::free;
          dyn.position[i]        = X[i] + (free ? un[d] : 0.0);
          dyn.velocity[i]        = free ? vn[d] : 0.0;
        }
      }
      dyn.update_forces();
      dyn.gather_state(); // the forces on the bridged nodes, everywhere
      impl->far[0]->set_state(u, v, 0.0);
      impl->far[1]->set_state(u, v, grip);
      // The constraint forces of this state: its accelerations must satisfy
      // the constraint too.
      for (unsigned int o = 0; o < 2; ++o)
        impl->constraint[o]->set_from_forces(
          impl->dyn.force.data(),
          impl->gather_columns(o, impl->far[o]->force).data());
      impl->gather_state();
      impl->constrain_forces();
    }

    double
    HybridModel::max_constraint_residual() const
    {
      impl->gather_state();
      double r = 0.0;
      for (unsigned int o = 0; o < 2; ++o)
        r = std::max(
          r,
          impl->constraint[o]->max_residual(impl->dyn.velocity.data(),
                                            impl->column_velocity[o].data()));
      return r;
    }

    double
    HybridModel::max_displacement_residual() const
    {
      impl->gather_state();
      const auto         &dyn = impl->dyn;
      std::vector<double> u(dyn.position.size());
      for (std::size_t i = 0; i < u.size(); ++i)
        u[i] = dyn.position[i] - dyn.lattice.reference_position[i];
      double r = 0.0;
      for (unsigned int o = 0; o < 2; ++o)
        r = std::max(r,
                     impl->constraint[o]->max_residual(
                       u.data(), impl->column_displacement[o].data()));
      return r;
    }

    double
    HybridModel::last_lattice_correction() const
    {
      return std::max(impl->constraint[0]->last_lattice_correction(),
                      impl->constraint[1]->last_lattice_correction());
    }

    std::array<double, 3>
    HybridModel::momentum() const
    {
      std::array<double, 3> p{{0, 0, 0}};
      const auto           &dyn   = impl->dyn;
      const auto            nodes = dyn.owned_nodes();
      for (std::size_t i = 3 * nodes.first; i < 3 * nodes.second; ++i)
        p[i % 3] += dyn.mass[i / 3] * dyn.velocity[i];
      if (dyn.n_ranks() > 1)
        for (double &x : p)
          x = dealii::Utilities::MPI::sum(x, impl->mpi_communicator);
      for (const auto &f : impl->far)
      {
        const std::array<double, 3> q = f->momentum();
        for (unsigned int d = 0; d < 3; ++d)
          p[d] += q[d];
      }
      return p;
    }

    double
    HybridModel::max_speed() const
    {
      const auto &dyn   = impl->dyn;
      const auto  nodes = dyn.owned_nodes();
      double      v     = 0.0;
      for (std::size_t i = 3 * nodes.first; i < 3 * nodes.second; ++i)
        v = std::max(v, std::abs(dyn.velocity[i]));
      if (dyn.n_ranks() > 1)
        v = dealii::Utilities::MPI::max(v, impl->mpi_communicator);
      for (const auto &f : impl->far)
        v = std::max(v, f->velocity.linfty_norm());
      return v;
    }

    const fe::FarField &
    HybridModel::far_field(const unsigned int which) const
    {
      return *impl->far.at(which);
    }
  } // namespace coupling
} // namespace ldemfem
