/**
 * @file
 * The force loops of LatticeDynamics: the bars of one chunk of nodes, by the
 * bar list (chunk_bar_loop()) or by rows (row_bar_loop()), and the half
 * kicks of one chunk (kick_drift_chunk(), kick_chunk()). StepSchedule::
 * team_forces() calls them chunk by chunk. Built with `-fno-math-errno
 * -ffp-contract=off` (CMakeLists.txt), as the vector loops they call.
 */

#include <ldemfem/time_integration/lattice_dynamics.h>
#include <ldemfem/time_integration/step_kernels.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ldemfem
{
  namespace time_integration
  {
    namespace
    {
      /// Bars per batch of the vector loop.
      constexpr std::size_t batch_size = 64;

      /// Two doubles (the x and y components) in one SIMD register.
      typedef double Pair __attribute__((vector_size(16), aligned(8)));

      inline Pair
      load_pair(const double *p)
      {
        Pair r;
        std::memcpy(&r, p, sizeof(r));
        return r;
      }

      inline void
      store_pair(double *p, const Pair v)
      {
        std::memcpy(p, &v, sizeof(v));
      }
    } // namespace

    void
    LatticeDynamics::chunk_bar_loop(const std::size_t c,
                                    const std::size_t node_end,
                                    double           *halo_out,
                                    const bool        scatter_a,
                                    ChunkSums        &sums)
    {
      if (structured())
      {
        row_bar_loop(c, node_end, halo_out, scatter_a, sums);
        return;
      }
      const std::uint32_t *ends = lattice.bar_nodes.data();
      const double        *l0   = bars.bar_rest_length.data();
      const double        *x    = position.data();
      double              *f    = force.data();

      alignas(64) double dx[batch_size], dy[batch_size], dz[batch_size];
      alignas(64) double fx[batch_size], fy[batch_size], fz[batch_size];
      alignas(64) double el[batch_size];
      double             trash[3];

      const std::size_t begin = partition.chunk_bar_start[c],
                        end   = partition.chunk_bar_start[c + 1];
      for (std::size_t first = begin; first < end; first += batch_size)
      {
        const std::uint32_t *e2 = ends + 2 * first;
        const std::size_t    n  = std::min(batch_size, end - first);
        // Prefetch the bar data of the batch after next (the hardware
        // prefetchers alone leave a lattice that does not fit in cache
        // 15 % slower).
        if (const std::size_t ahead = first + 2 * batch_size; ahead < end)
        {
          for (std::size_t q = 0; q < batch_size; q += 8)
          {
            __builtin_prefetch(l0 + ahead + q);
            __builtin_prefetch(bars.stiffness_.data() + ahead + q);
            __builtin_prefetch(bars.secant.data() + ahead + q);
            __builtin_prefetch(ends + 2 * (ahead + q));
          }
          for (std::size_t q = 0; q < batch_size; q += 16)
            __builtin_prefetch(bars.elastic_limit.data() + ahead + q);
        }
        // Gather the bar vectors; x and y as a pair, the first node's
        // coordinates kept over its run of bars.
        for (std::size_t j = 0; j < n;)
        {
          const std::size_t a3  = 3 * std::size_t(e2[2 * j]);
          const Pair        xya = load_pair(x + a3);
          const double      za  = x[a3 + 2];
          do
          {
            const std::size_t c3 = 3 * std::size_t(e2[2 * j + 1]);
            const Pair        d  = load_pair(x + c3) - xya;
            dx[j]                = d[0];
            dy[j]                = d[1];
            dz[j]                = x[c3 + 2] - za;
            ++j;
          } while (j < n && 3 * std::size_t(e2[2 * j]) == a3);
        }

        // The fast path for every bar, in vector registers.
        const Batch batch{n,
                          dx,
                          dy,
                          dz,
                          l0 + first,
                          bars.stiffness_.data() + first,
                          bars.secant.data() + first,
                          bars.elastic_limit.data() + first,
                          fx,
                          fy,
                          fz,
                          el};
        // Bars past their elastic limit: the bilinear law.
        if (step_kernels.batch_forces(batch))
          for (std::size_t j = 0; j < n; ++j)
            if (el[j] > static_cast<double>(bars.elastic_limit[first + j]))
            {
              const double l
                = std::sqrt(dx[j] * dx[j] + dy[j] * dy[j] + dz[j] * dz[j]);
              const double g = bars.law_tension(first + j,
                                                first + j,
                                                el[j],
                                                sums.damaged,
                                                sums.broken)
                               / l;
              fx[j] = g * dx[j];
              fy[j] = g * dy[j];
              fz[j] = g * dz[j];
            }

        if (!scatter_a)
        {
          // Only the forces on the next block, into its halo.
          for (std::size_t j = 0; j < n; ++j)
          {
            const std::size_t cn = e2[2 * j + 1];
            if (cn >= node_end && halo_out != nullptr)
            {
              double *h = halo_out + 3 * (cn - node_end);
              h[0] -= fx[j];
              h[1] -= fy[j];
              h[2] -= fz[j];
            }
          }
          continue;
        }

        // Add them to the nodes in bar order; the force on the first node
        // of a run of bars stays in registers.
        for (std::size_t j = 0; j < n;)
        {
          const std::size_t a3  = 3 * std::size_t(e2[2 * j]);
          Pair              fa  = load_pair(f + a3);
          double            fza = f[a3 + 2];
          do
          {
            const std::size_t cn = e2[2 * j + 1];
            const Pair        p  = {fx[j], fy[j]};
            fa += p;
            fza += fz[j];
            double *fc = f + 3 * cn;
            if (cn >= node_end)
              fc = halo_out != nullptr ? halo_out + 3 * (cn - node_end) : trash;
            store_pair(fc, load_pair(fc) - p);
            fc[2] -= fz[j];
            ++j;
          } while (j < n && 3 * std::size_t(e2[2 * j]) == a3);
          store_pair(f + a3, fa);
          f[a3 + 2] = fza;
        }
      }
    }

    void
    LatticeDynamics::row_bar_loop(const std::size_t c,
                                  const std::size_t node_end,
                                  double           *halo_out,
                                  const bool        scatter_a,
                                  ChunkSums        &sums)
    {
      // Chunk c is row c; the next row starts at n1. Blocks end at rows, so
      // the next row is either in this block or at node_end (the halo, or
      // another rank's: not wanted).
      if (c >= rows->n_rows())
        return; // nodes after the top row (platen nodes): no sorted bars
      const std::size_t n0 = c * partition.chunk_nodes,
                        n1 = n0 + partition.chunk_nodes;
      double *up           = nullptr;
      if (c + 1 < rows->n_rows())
        up = n1 < node_end ? force.data() + 3 * n1 : halo_out;
      if (!scatter_a && (up == nullptr || n1 < node_end))
        return; // nothing for the halo
      // The next row stays in the kernel's buffers if it is this block's
      // (then it is this thread's next call, and its forces start at zero).
      const bool        keep_up = scatter_a && up != nullptr && n1 < node_end;
      const std::size_t s0      = rows->row_first_bar(c);
      const StructuredRows::Row arrays{
        position.data(),
        scatter_a ? force.data() + 3 * n0 : nullptr,
        up,
        bars.secant.data() + s0,
        bars.slot_stiffness.data() + s0,
        bars.elastic_limit.data() + s0,
        bars.kappa_.data(),
        bars.eps_p_.data(),
        bars.eps_r_.data(),
        keep_up,
        this,
        schedule.generation(),
        plane_strain,
        summing_row_energies && scatter_a ? &row_elastic[c] : nullptr};
      BarStates::PastLimit law(bars, sums.damaged, sums.broken);
      sums.broken += rows->row_forces(c, arrays, law);
    }

    void
    LatticeDynamics::kick_drift_chunk(const std::size_t c)
    {
      const std::size_t n0 = c * partition.chunk_nodes;
      const std::size_t n1
        = std::min(lattice.n_nodes(), n0 + partition.chunk_nodes);
      double       *x = position.data();
      double       *v = velocity.data();
      const double *f = force.data();
      // Prefetch the next chunk, which is kicked next. Not by rows: a chunk
      // is then a whole row, whose prefetches in one burst stall the kick,
      // and the hardware prefetchers stream rows well (doc/performance.md).
      if (!structured())
      {
        const std::size_t n2
          = std::min(lattice.n_nodes(), n1 + partition.chunk_nodes);
        for (std::size_t q = 3 * n1; q < 3 * n2; q += 8)
        {
          __builtin_prefetch(x + q);
          __builtin_prefetch(v + q);
          __builtin_prefetch(f + q);
        }
        if (c + 1 < dofs.chunk_free.size())
          for (std::size_t q = dofs.inverse_mass_start[c + 1];
               q < dofs.inverse_mass_start[c + 2];
               q += 8)
            __builtin_prefetch(dofs.free_inverse_mass.data() + q);
        for (std::size_t q = n1; q < n2; q += 8)
          __builtin_prefetch(mass.data() + q);
      }
      ChunkSums &sums = chunk_sums[c];
      if (kick_pending)
      {
        // The last step's second half kick first, in the same pass: the
        // sum between the kicks ends the last step's damping and starts
        // this one's.
        const double s        = kick_chunk(c, KickPass::both);
        sums.previous_damping = sums.first_half + s;
        sums.first_half       = s;
      }
      else
        sums.first_half = kick_chunk(c, KickPass::first);
      const double *X = lattice.reference_position.data();
      for (std::size_t k = dofs.driven_chunk_start[c];
           k < dofs.driven_chunk_start[c + 1];
           ++k)
      {
        const std::size_t i         = dofs.driven_dofs[k];
        dofs.driven_force_before[k] = f[i];
        x[i]                        = X[i] + dofs.driven_target[k];
      }
    }
  } // namespace time_integration
} // namespace ldemfem
