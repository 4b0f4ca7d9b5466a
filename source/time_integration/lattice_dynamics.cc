/**
 * @file
 * LatticeDynamics: set-up, the DOF and platen calls, the step (advance())
 * and the energies. The force loops of a chunk are in lattice_forces.cc,
 * the thread schedule in step_schedule.cc, the vector loops in
 * step_kernels.cc.
 */

#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ldemfem
{
  namespace time_integration
  {
    namespace
    {
      /// Bars per thread below which the default uses fewer threads.
      constexpr std::size_t min_bars_per_thread = 16384;

      unsigned int
      thread_id()
      {
#ifdef _OPENMP
        return omp_get_thread_num();
#else
        return 0;
#endif
      }

      unsigned int
      team_size()
      {
#ifdef _OPENMP
        return omp_get_num_threads();
#else
        return 1;
#endif
      }
    } // namespace

    LatticeDynamics::LatticeDynamics(const lattice::Lattice &lattice_,
                                     const double            youngs_modulus,
                                     std::vector<double>     eps_p_,
                                     std::vector<double>     eps_r_)
      : lattice(lattice_)
      , position(lattice_.reference_position)
      , velocity(lattice_.n_dofs(), 0.0)
      , force(lattice_.n_dofs(), 0.0)
      , mass(lattice_.mass)
      , bars(lattice_, youngs_modulus, std::move(eps_p_), std::move(eps_r_))
      , partition(lattice_)
      , dofs(lattice_.n_dofs())
    {
      unsorted_force.assign(3 * partition.unsorted_bars.size(), 0.0);
      unsorted_sums.assign(partition.n_unsorted_chunks(), ChunkSums());
      rows = StructuredRows::build(lattice);
      if (rows != nullptr
          && rows->row_first_bar(rows->n_rows()) != partition.n_sorted)
        rows.reset();
      set_block_size(0); // also sets the bar states from kappa
      update_forces();
    }

    void
    LatticeDynamics::set_block_size(const std::size_t nodes_per_block)
    {
      complete_step();
      block_size_requested = nodes_per_block;
      repartition();
    }

    void
    LatticeDynamics::repartition()
    {
      partition.cut(block_size_requested, structured() ? rows->row_nodes() : 0);
      bars.lay_out(structured());
      halo.assign(n_blocks() * 3 * partition.span, 0.0);
      chunk_sums.assign(partition.n_chunks(), ChunkSums());
      dofs.invalidate();
      const int n_procs = ranks.n_ranks();
      if (static_cast<std::size_t>(n_procs) > n_blocks())
        throw std::invalid_argument(
          "the lattice (" + std::to_string(lattice.n_nodes()) + " nodes) makes "
          + std::to_string(n_blocks()) + " blocks of at least "
          + std::to_string(partition.block_nodes)
          + " nodes (four rows), too few for " + std::to_string(n_procs)
          + " MPI ranks: run on at most " + std::to_string(n_blocks())
          + " ranks");
      ranks.assign_blocks(partition);
      refresh_bar_states();
    }

    std::pair<std::size_t, std::size_t>
    LatticeDynamics::owned_nodes() const
    {
      const auto [c0, c1]
        = partition.rank_chunks(ranks.rank(), ranks.n_ranks());
      const std::size_t chunk_nodes = partition.chunk_nodes;
      return {std::min(lattice.n_nodes(), c0 * chunk_nodes),
              std::min(lattice.n_nodes(), c1 * chunk_nodes)};
    }

    void
    LatticeDynamics::set_communicator(const MPI_Comm comm)
    {
      complete_step();
      ranks.set_communicator(comm);
      try
      {
        repartition();
      }
      catch (...)
      {
        ranks.set_single_rank();
        repartition();
        throw;
      }
    }

    void
    LatticeDynamics::gather_state()
    {
      complete_step();
      if (ranks.n_ranks() == 1)
        return;
      // kappa of the sorted bars (the unsorted ones are computed everywhere).
      ranks.gather(partition,
                   lattice.n_nodes(),
                   {&position, &velocity, &force},
                   bars.kappa_in_place());
      // The secant factors and limits of the other ranks' bars stay as they
      // were: this rank never steps those bars (the crossing ones it does
      // step have the same history on both ranks), and update_forces() or
      // a new partition refresh them all.
    }

    void
    LatticeDynamics::set_n_threads(const unsigned int n)
    {
      requested_threads = n;
    }

    unsigned int
    LatticeDynamics::n_threads() const
    {
#ifdef _OPENMP
      if (requested_threads > 0)
        return requested_threads;
      // By default no more threads than there is work for: a barrier costs
      // microseconds (much more on a loaded machine).
      const std::size_t by_work
        = std::max<std::size_t>(1, lattice.n_bars() / min_bars_per_thread);
      return static_cast<unsigned int>(
        std::min<std::size_t>(omp_get_max_threads(), by_work));
#else
      return 1;
#endif
    }

    void
    LatticeDynamics::refresh_bar_states()
    {
      const std::size_t n_chunks = chunk_sums.size();
      const auto       &start    = partition.chunk_bar_start;
#pragma omp          parallel for schedule(static) num_threads(n_threads())
      for (std::size_t c = 0; c < n_chunks; ++c)
      {
                 ChunkSums &s = chunk_sums[c];
                 s.damaged = s.broken = 0;
                 for (std::size_t b = start[c]; b < start[c + 1]; ++b)
                 {
                   bars.store(b, state_slot(c, b));
                   s.damaged += bars.damaged(b);
                   s.broken += bars.broken(b);
        }
      }
      const auto &unsorted_bars = partition.unsorted_bars;
      for (std::size_t u = 0; u < unsorted_bars.size(); ++u)
      {
                 ChunkSums        &s = unsorted_sums[u / NodePartition::unsorted_chunk];
                 const std::size_t b = unsorted_bars[u];
                 if (u % NodePartition::unsorted_chunk == 0)
          s.damaged = s.broken = 0;
        bars.store(b, b);
                 s.damaged += bars.damaged(b);
                 s.broken += bars.broken(b);
      }
    }

    void
    LatticeDynamics::scale_masses(const std::vector<double> &node_scale)
    {
               complete_step();
               if (node_scale.size() != mass.size())
        throw std::invalid_argument("one mass scale per node needed");
      for (std::size_t n = 0; n < mass.size(); ++n)
               {
                 if (!(node_scale[n] > 0.0))
          throw std::invalid_argument("mass scales must be positive");
        mass[n] = lattice.mass[n] * node_scale[n];
      }
               dofs.invalidate(); // the inverse masses
    }

    void
    LatticeDynamics::set_dof_kind(const std::uint32_t node,
                                  const unsigned int  component,
                                  const DofKind       kind)
    {
               complete_step();
               const std::size_t dof = 3 * std::size_t(node) + component;
               dofs.set_kind(dof, kind);
               if (kind != DofKind::free)
        velocity[dof] = 0.0;
    }

             void
    LatticeDynamics::set_follower(const std::uint32_t node,
                                  const unsigned int  component,
                                  const std::uint32_t leader)
    {
               complete_step();
               if (mass[node] > 0.0)
        throw std::invalid_argument("node " + std::to_string(node)
                                    + " has a mass: only a massless node "
                                               "can follow another");
      set_dof_kind(node, component, DofKind::fixed);
               dofs.add_follower(3 * std::size_t(node) + component,
                        3 * std::size_t(leader) + component);
    }

    std::size_t
    LatticeDynamics::leader_of(const std::size_t dof) const
    {
               return dofs.leader_of(dof);
    }

    void
    LatticeDynamics::add_tilting_platen(const std::vector<std::uint32_t> &nodes,
                                        const double hinge_x,
                                        const double hinge_y,
                                        const bool   pulled,
                                        const bool   carries_x)
    {
               complete_step();
               if (n_steps_taken != 0)
        throw std::invalid_argument("a tilting platen must be added before "
                                             "the first step");
      const loading::TiltingPlaten &p = platens.add(lattice.reference_position,
                                                    mass,
                                                    nodes,
                                                    hinge_x,
                                                    hinge_y,
                                                    pulled,
                                                    carries_x);
               for (const std::uint32_t n : p.nodes)
        set_dof_kind(n, 1, DofKind::driven);
      for (const std::uint32_t n : p.x_nodes)
        set_dof_kind(n, 0, DofKind::driven);
    }

             std::vector<double>
    LatticeDynamics::platen_state() const
    {
               return platens.state();
    }

    void
    LatticeDynamics::set_platen_state(const std::vector<double> &state)
    {
               platens.set_state(state);
    }

    void
    LatticeDynamics::update_platen_moments()
    {
               platens.update_moments([this](const std::vector<std::uint32_t> &nodes,
                                    const unsigned int                axis,
                                    const std::vector<double>        &weights)
                             { return bar_force_sum(nodes, axis, weights); });
    }

    void
    LatticeDynamics::refresh_dof_tables()
    {
               check_plane_strain();
               dofs.list_driven_dofs(partition, displacement, platens);
               dofs.cache_inverse_masses(partition, lattice.n_nodes(), mass);
    }

    double
    LatticeDynamics::max_frequency_bound() const
    {
               const std::vector<double> &stiffness = bars.stiffness();
               std::vector<double>        row(lattice.n_dofs(), 0.0);
               for (std::size_t b = 0; b < lattice.n_bars(); ++b)
               {
                 const std::uint32_t a = lattice.bar_nodes[2 * b];
                 const std::uint32_t c = lattice.bar_nodes[2 * b + 1];
                 double              n[3], sum = 0.0;
                 for (unsigned int d = 0; d < 3; ++d)
                 {
                   n[d] = std::abs(lattice.reference_position[3 * c + d]
                          - lattice.reference_position[3 * a + d])
                          / lattice.rest_length(b);
                   sum += n[d];
        }
                 for (unsigned int d = 0; d < 3; ++d)
                 {
                   const double r = 2.0 * stiffness[b] * n[d] * sum;
                   row[3 * a + d] += r;
                   row[3 * c + d] += r;
        }
      }
               double w2 = 0.0;
               for (std::size_t node = 0; node < lattice.n_nodes(); ++node)
        for (unsigned int d = 0; d < 3; ++d)
          if (dofs.kind(3 * node + d) == DofKind::free)
            w2 = std::max(w2, row[3 * node + d] / mass[node]);
      return std::sqrt(platens.frequency_bound(row, w2));
    }

    void
    LatticeDynamics::set_time_step(const double time_step, const double damping)
    {
               complete_step(); // with the old time step
               if (!(time_step > 0.0) || !(damping >= 0.0))
        throw std::invalid_argument("time step must be positive and damping "
                                             "non-negative");
      dt            = time_step;
               damping_coeff = damping;
    }

    void
    LatticeDynamics::use_structured_rows(const bool on)
    {
               structured_on = on;
               set_block_size(block_size_requested);
               update_forces();
    }

    void
    LatticeDynamics::count_bars()
    {
               double total[2];
               ranks.sum_chunks_over_blocks(
        partition,
        block_partials,
        2,
        [this](const std::size_t c, double *p)
        {
          p[0] += static_cast<double>(chunk_sums[c].damaged);
          p[1] += static_cast<double>(chunk_sums[c].broken);
        },
        total);
               set_counts(total[0], total[1]);
    }

    void
    LatticeDynamics::set_counts(const double sorted_damaged,
                                const double sorted_broken)
    {
               // The unsorted bars are the same on every rank: counted once, here.
      std::size_t n_damaged = static_cast<std::size_t>(sorted_damaged);
      std::size_t n_broken  = static_cast<std::size_t>(sorted_broken);
      for (const ChunkSums &s : unsorted_sums)
      {
                 n_damaged += s.damaged;
                 n_broken += s.broken;
      }
      counts.broken    = n_broken;
      counts.damaged   = n_damaged - n_broken;
      counts.undamaged = lattice.n_bars() - n_damaged;
    }

    void
    LatticeDynamics::check_plane_strain()
    {
               plane_strain    = structured();
               const double *X = lattice.reference_position.data();
               for (std::size_t n = 0; plane_strain && n < lattice.n_module_nodes(); ++n)
        plane_strain = dofs.kind(3 * n + 2) == DofKind::fixed
                       && position[3 * n + 2] == X[3 * n + 2];
    }

             void
    LatticeDynamics::update_forces()
    {
               complete_step();
               row_elastic_valid = false;
               check_plane_strain();
               dofs.move_followers(position);
               refresh_bar_states();
               schedule.start(ranks.first_block(), ranks.end_block(), n_threads());
#pragma omp parallel num_threads(n_threads())
      schedule.team_forces(*this,
                           StepMode::forces_only,
                           thread_id(),
                           team_size());
      count_bars();
      update_platen_moments();
             }

             void
             LatticeDynamics::step(const double next_displacement)
             {
               advance(next_displacement, StepMode::full_step);
             }

             void
             LatticeDynamics::step_deferred(const double next_displacement)
             {
               advance(next_displacement, StepMode::deferred_step);
             }

             void
             LatticeDynamics::require_completed_step(const char *what) const
             {
               if (kick_pending)
        throw std::logic_error(
          std::string(what)
          + ": the second half kick of the last step_deferred() is still "
                     "pending (call complete_step() first)");
    }

             void
             LatticeDynamics::complete_step()
             {
               if (!kick_pending)
        return;
      const std::size_t c_first
                 = partition.block_chunk_start[ranks.first_block()];
               const std::size_t c_last = partition.block_chunk_start[ranks.end_block()];
         #pragma omp parallel for schedule(static) num_threads(n_threads())
      for (std::size_t c = c_first; c < c_last; ++c)
        chunk_sums[c].damping
          = chunk_sums[c].first_half + kick_chunk(c, KickPass::second);
      double total = 0.0;
      ranks.sum_chunks_over_blocks(
        partition,
        block_partials,
        1,
        [this](const std::size_t c, double *p)
        { p[0] += chunk_sums[c].damping; },
        &total);
      add_completed_damping(0.5 * dt * total);
      kick_pending = false;
    }

    void
    LatticeDynamics::add_completed_damping(const double nodes)
    {
               work.damping += nodes;
               if (!platens.empty())
        work.damping += pending_platen_damping;
    }

             void
    LatticeDynamics::advance(const double   next_displacement,
                             const StepMode mode)
    {
               if (!dofs.driven_valid())
        refresh_dof_tables();
      if (n_steps_taken == 0)
               {
                 dofs.check_masses(mass);
                 refresh_bar_states();
      }
               const double  h = 0.5 * dt;
               const double *f = force.data();

               // The platens' first half kick and drift (with last step's moments),
               // then where every driven DOF goes.
               double platen_damping = 0.0;
               platens.first_half_kick(h, dt, damping_coeff, platen_damping);
               for (std::size_t k = 0; k < dofs.driven_dofs.size(); ++k)
        dofs.driven_target[k] = dofs.driven_platen[k] == DofTable::no_platen
                                           ? next_displacement
                                           : platens.displacement(dofs.driven_platen[k],
                                                         dofs.driven_factor[k],
                                                         dofs.driven_lever[k],
                                                         next_displacement);

      // One team for the whole step: the first half kick and drift (with
      // the driven DOFs, and the last step's second half kick if it is
               // pending), the forces and the second half kick (unless deferred),
               // chunk by chunk (StepSchedule::team_forces()).
               const bool completes_last = kick_pending;
               row_elastic_valid         = false;
               const bool row_energies   = energies_requested && structured();
               energies_requested        = false;
               if (row_energies)
        row_elastic.assign(chunk_sums.size(), 0.0);
      summing_row_energies = row_energies;
               schedule.start(ranks.first_block(), ranks.end_block(), n_threads());
#pragma omp parallel num_threads(n_threads())
      schedule.team_forces(*this, mode, thread_id(), team_size());
      schedule.after_step();
      kick_pending = mode == StepMode::deferred_step;

      // Per block of this rank: the damping power (of the last step if its
      // second half kick was done now, and of this one unless deferred),
      // the external work of the grips (the grip force is minus the bar
      // force) and the bar counts; then summed over the blocks in block
      // order.
      const double du = next_displacement - displacement;
      double       total[5];
      ranks.sum_chunks_over_blocks(
        partition,
        block_partials,
        5,
        [this, du, f](const std::size_t c, double *p)
        {
          p[0] += chunk_sums[c].previous_damping;
          p[1] += chunk_sums[c].damping;
          for (std::size_t k = dofs.driven_chunk_start[c];
               k < dofs.driven_chunk_start[c + 1];
               ++k)
            p[2] -= 0.5 * (dofs.driven_force_before[k] + f[dofs.driven_dofs[k]])
                    * du * dofs.driven_factor[k];
          p[3] += static_cast<double>(chunk_sums[c].damaged);
          p[4] += static_cast<double>(chunk_sums[c].broken);
        },
        total);
      set_counts(total[3], total[4]);
      if (completes_last)
        add_completed_damping(h * total[0]);
      work.external_work += total[2];
      if (!kick_pending)
        work.damping += h * total[1];

      // The platens' second half kick (implicit damping, as the nodes').
      if (!platens.empty())
      {
                 update_platen_moments();
                 platens.second_half_kick(h, damping_coeff, platen_damping);
                 // Added after the nodes' damping of the step, as without deferral.
                 if (kick_pending)
          pending_platen_damping = h * platen_damping;
        else
          work.damping += h * platen_damping;
      }
               displacement = next_displacement;
      current_time += dt;
      ++n_steps_taken;
      summing_row_energies = false;
      row_elastic_valid    = row_energies;
             }

             double
             LatticeDynamics::bar_force_sum(const std::vector<std::uint32_t> &nodes,
                                   const unsigned int                axis) const
             {
               return bar_force_sum(nodes, axis, {});
             }

             double
             LatticeDynamics::bar_force_sum(const std::vector<std::uint32_t> &nodes,
                                   const unsigned int                axis,
                                   const std::vector<double> &weights) const
             {
               const auto term = [&](const std::size_t i)
               {
        const double f = force[3 * std::size_t(nodes[i]) + axis];
        return weights.empty() ? f : weights[i] * f;
      };
               double sum = 0.0;
               if (ranks.n_ranks() == 1)
               {
                 for (std::size_t i = 0; i < nodes.size(); ++i)
          sum += term(i);
        return sum;
      }
               // Each term from the rank that moves the node (zeros elsewhere, so the
               // reduction is exact), then summed in the given order.
               const auto          own = owned_nodes();
               std::vector<double> terms(nodes.size(), 0.0);
               for (std::size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i] >= own.first && nodes[i] < own.second)
          terms[i] = term(i);
      ranks.add_over_ranks(terms);
               for (const double t : terms)
        sum += t;
      return sum;
             }

             Energies
             LatticeDynamics::energies() const
             {
               require_completed_step("energies()");
               Energies                   e             = work;
               const std::size_t          n_chunks      = chunk_sums.size();
               const std::size_t          n_nodes       = lattice.n_nodes();
               const std::size_t          n_uc          = unsorted_sums.size();
               const std::size_t          chunk_nodes   = partition.chunk_nodes;
               const auto                &unsorted_bars = partition.unsorted_bars;
               constexpr std::size_t      unsorted_chunk = NodePartition::unsorted_chunk;
               const std::vector<double> &kappa          = bars.kappa();
               const std::vector<double> &eps_p          = bars.eps_p();
               const std::vector<double> &eps_r          = bars.eps_r();
               const std::vector<double> &stiffness = bars.stiffness();
               // Per chunk: kinetic, elastic, fracture.
               std::vector<double>  partial(3 * (n_chunks + n_uc), 0.0);
               const double        *x    = position.data();
               const std::uint32_t *ends = lattice.bar_nodes.data();
               // The dissipated energy of bar b, if it is damaged, into sums[2].
               const auto add_fracture = [&](const std::size_t b, double *sums)
               {
        if (kappa[b] > eps_p[b])
        {
          const double l0 = lattice.rest_length(b);
          sums[2] += constitutive::dissipated_energy(
            stiffness[b] * l0, l0, kappa[b], eps_p[b], eps_r[b]);
        }
      };
               const auto bar_energies
                 = [&](const std::size_t b, const std::size_t slot, double *sums)
               {
        const std::size_t a3 = 3 * std::size_t(ends[2 * b]);
        const std::size_t c3 = 3 * std::size_t(ends[2 * b + 1]);
        const double      dx = x[c3] - x[a3], dy = x[c3 + 1] - x[a3 + 1],
                     dz = x[c3 + 2] - x[a3 + 2];
        const double el
          = std::sqrt(dx * dx + dy * dy + dz * dz) - lattice.rest_length(b);
        sums[1] += 0.5 * bars.current_tension(b, slot, el) * el;
        add_fracture(b, sums);
      };
               const std::size_t c_first
                 = partition.block_chunk_start[ranks.first_block()];
               const std::size_t c_last = partition.block_chunk_start[ranks.end_block()];
               const auto       &chunk_bar_start = partition.chunk_bar_start;
               const bool        from_rows       = row_elastic_valid;
         #pragma omp parallel num_threads(n_threads())
      {
         #pragma omp for schedule(static)
        for (std::size_t c = c_first; c < c_last; ++c)
        {
                   double           *sums = partial.data() + 3 * c;
                   const std::size_t n1 = std::min(n_nodes, (c + 1) * chunk_nodes);
                   for (std::size_t node = c * chunk_nodes; node < n1; ++node)
            sums[0] += 0.5 * mass[node]
                       * (velocity[3 * node] * velocity[3 * node]
                          + velocity[3 * node + 1] * velocity[3 * node + 1]
                          + velocity[3 * node + 2] * velocity[3 * node + 2]);
          if (from_rows)
                   {
                     // The row kernel's sum of this step (request_energies()).
            sums[1] = row_elastic[c];
            for (std::size_t b = chunk_bar_start[c]; b < chunk_bar_start[c + 1];
                 ++b)
              add_fracture(b, sums);
          }
          else
            for (std::size_t b = chunk_bar_start[c]; b < chunk_bar_start[c + 1];
                 ++b)
              bar_energies(b, state_slot(c, b), sums);
        }
#pragma omp for schedule(static)
        for (std::size_t uc = 0; uc < n_uc; ++uc)
        {
          const std::size_t u_end
            = std::min(unsorted_bars.size(), (uc + 1) * unsorted_chunk);
          for (std::size_t u = uc * unsorted_chunk; u < u_end; ++u)
            bar_energies(unsorted_bars[u],
                         unsorted_bars[u],
                         partial.data() + 3 * (n_chunks + uc));
        }
      }
      // Per block of this rank, summed over the blocks in block order; then
      // the unsorted bars (the same on every rank).
      std::vector<double> blocks;
      double              total[3];
      ranks.sum_chunks_over_blocks(
        partition,
        blocks,
        3,
        [&partial](const std::size_t c, double *p)
        {
          for (unsigned int w = 0; w < 3; ++w)
            p[w] += partial[3 * c + w];
        },
        total);
      for (std::size_t c = n_chunks; c < n_chunks + n_uc; ++c)
        for (unsigned int w = 0; w < 3; ++w)
          total[w] += partial[3 * c + w];
      platens.add_kinetic_energy(total[0]);
      e.kinetic  = total[0];
      e.elastic  = total[1];
      e.fracture = total[2];
      return e;
    }
  } // namespace time_integration
} // namespace ldemfem
