#ifndef ldemfem_time_integration_lattice_dynamics_h
#define ldemfem_time_integration_lattice_dynamics_h

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/tilting_platens.h>
#include <ldemfem/time_integration/bar_states.h>
#include <ldemfem/time_integration/dof_table.h>
#include <ldemfem/time_integration/model_state.h>
#include <ldemfem/time_integration/node_partition.h>
#include <ldemfem/time_integration/rank_exchange.h>
#include <ldemfem/time_integration/step_kernels.h>
#include <ldemfem/time_integration/step_schedule.h>
#include <ldemfem/time_integration/structured_rows.h>

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * The explicit dynamics of a lattice (doc/model.md §5):
     * \f$M a + c M v + F_{int}(x) = F_{ext}\f$ with lumped M and
     * mass-proportional damping, stepped by central differences in velocity
     * Verlet form. Bar strains come from the current coordinates every step
     * (\f$\varepsilon = (l - l_0)/l_0\f$), so large displacements need
     * nothing more. Each bar follows the bilinear law of
     * constitutive::secant_factor().
     *
     * <h3>How the step is computed (doc/performance.md)</h3>
     * The bar loop works on the lattice's flat arrays in bar order. A bar
     * whose elongation is below its current elastic limit (\f$\varepsilon_p
     * l_0\f$ while undamaged, \f$\kappa l_0\f$ once damaged) takes a fast
     * path with no branch: \f$F = k s (l - l_0)\f$ with the stored secant
     * factor s (1 in compression). Only a bar past its limit calls the
     * bilinear law, which updates \f$\kappa\f$, s and the limit.
     *
     * Threads (OpenMP) share the work by blocks of consecutive nodes. The
     * force on a node is summed in bar order exactly as a serial loop over
     * the bars would sum it: each block first receives, from a small halo
     * buffer, the contributions of the bars of the previous block that
     * reach into it, and a node's force is final (and its velocity updated)
     * as soon as the loop has passed its own bars; the first half kick and
     * drift of a node run just before the loop first reaches it, so a step
     * reads each node's data from memory once. Positions, velocities,
     * forces and \f$\kappa\f$ are therefore bit-for-bit the same for every
     * number of threads and every block size; sums (energies, counts) are
     * reduced over fixed chunks of nodes in a fixed order, so they do not
     * depend on the number of threads either.
     *
     * step_deferred() (what the simulator uses) leaves a step's second half
     * kick to the next step, which does it in the pass of its own first
     * half kick and drift: one pass over the nodes per step instead of two,
     * and the same bits as step(); complete_step() does it on demand.
     *
     * <h3>The structured step (doc/performance.md)</h3>
     * On a full \f$n_x \times n_y \times 1\f$ lattice (StructuredRows::
     * build() recognises it; the paper's specimens are such lattices) the
     * bar loop runs by rows of modules instead of over the bar list: chunks
     * are rows, and StructuredRows::row_forces() computes each of the 15
     * bar families of a row as a unit-stride vector loop, with the secant
     * factors, elastic limits and a copy of the stiffnesses stored per
     * family (slot order), and adds the forces to the nodes in the bar
     * list's order: the same bits as the bar list (tests/unit/
     * structured_rows_test.cc), for any number of threads and ranks. A
     * damaged bar past its limit gets the bilinear law inside the family's
     * vector loop (reading and updating kappa, eps_p, eps_r by bar id);
     * only an undamaged one past its limit calls law_tension().
     * use_structured_rows() switches it off.
     *
     * The bar list needs the bars sorted by their smaller node, as
     * lattice::Lattice numbers them; bars that break that order (the platen
     * links, which come last) are computed separately and added to their nodes
     * after all sorted bars, which again is the serial order when they come
     * last.
     *
     * <h3>MPI (set_communicator())</h3>
     * Ranks share the blocks as threads do: rank r of R takes the blocks
     * [r nb / R, (r+1) nb / R), i.e. a y-slab of the specimen, since nodes
     * are numbered row by row. Every rank holds the whole lattice and these
     * arrays but moves only its own nodes; each step, after the first half
     * kick and drift, it receives the positions of the nodes its bars and
     * the halo of its first block read on other ranks (about one row of
     * module nodes from each neighbour, and the end nodes of the unsorted
     * bars, which every rank computes) and sends its own. Sums are reduced
     * per block in block order (one MPI_Allreduce of a few numbers per
     * block and step), so positions, velocities, forces, \f$\kappa\f$,
     * energies and counts are bit for bit the same for any number of ranks
     * and threads. Between steps only the nodes and bars of the rank are
     * current; gather_state() makes the public arrays current everywhere
     * (for output and checkpoints).
     *
     * Threads take runs of consecutive blocks, split by ThreadBalance so
     * that they finish together. They wait for each other at the fork and
     * the join of the step's one parallel region; in between only for their
     * neighbours (flags, spinning 20 us and then yielding), or, with platen
     * links, ranks or followers, at two team barriers. On a machine shared
     * with other work set OMP_WAIT_POLICY=passive, or use one thread: with
     * the default policy a thread waiting in OpenMP spins on the core its
     * partner needs.
     *
     * <h3>Who does what</h3>
     * This class is the thin front the simulator, the models and the tests
     * call; the jobs are done by its parts: StepKernels (the vector loops,
     * per instruction set), NodePartition (chunks, blocks, halo sizes, the
     * unsorted bars), RankExchange (the positions sent between ranks, the
     * sums in block order), DofTable (DOF kinds, followers, driven DOFs,
     * the inverse-mass cache), BarStates (the bars' law parameters and
     * histories, the stored fast-path state, the law adapters),
     * StepSchedule (which thread does which blocks when: team_forces()),
     * loading::TiltingPlatens (the rotating grips' hook). The force loops
     * of a chunk are in lattice_forces.cc, the step and the energies in
     * lattice_dynamics.cc, the benchmark figures in
     * lattice_dynamics_figures.cc.
     *
     * Plain arrays, no deal.II.
     */
    class LatticeDynamics
    {
    public:
      /**
       * Set up the dynamics of @p lattice whose bars have Young's modulus
       * @p youngs_modulus [Pa], critical strains @p eps_p and limit strains
       * @p eps_r (one per bar). All DOFs are free and at rest at the
       * reference position.
       */
      LatticeDynamics(const lattice::Lattice &lattice,
                      const double            youngs_modulus,
                      std::vector<double>     eps_p,
                      std::vector<double>     eps_r);

      /**
       * Use the nodal masses \f$s_n m_n\f$ instead of the lattice's
       * \f$m_n\f$ (e.g. the bridging-domain weights \f$s = \alpha\f$);
       * @p node_scale has one positive entry per node.
       */
      void scale_masses(const std::vector<double> &node_scale);

      /// Set how DOF @p component (0, 1, 2) of @p node moves.
      void set_dof_kind(const std::uint32_t node,
                        const unsigned int  component,
                        const DofKind       kind);

      /**
       * Let DOF @p component of the massless @p node follow the same DOF of
       * @p leader: after every drift \f$x_{node} = x_{leader}\f$ in that
       * component (DofKind::follows). For a node whose one bar must carry no
       * force in that direction (a platen node of a frictionless platen, on
       * its half link along y, followed in x): the bar then stays parallel to
       * the other axes, which is the equilibrium of the massless node.
       */
      void set_follower(const std::uint32_t node,
                        const unsigned int  component,
                        const std::uint32_t leader);

      /// The DOF that DOF @p dof follows (set_follower()); @p dof itself if
      /// it follows none.
      std::size_t leader_of(const std::size_t dof) const;

      /**
       * Make @p nodes a rigid platen on a hinge at \f$(x_h, y_h)\f$
       * (@p hinge_x, @p hinge_y [m]) that can tilt about z (doc/model.md §2c,
       * Grips/Type = rotating). Node i, at reference \f$(X_i, Y_i)\f$,
       * moves as \f$u_{y,i} = a\,U + \theta\,(X_i - x_h)\f$ and, with
       * @p carries_x, \f$u_{x,i} = -\theta\,(Y_i - y_h)\f$ (small
       * rotations; without it, and at \f$Y_i = y_h\f$, x keeps its kind,
       * e.g. fixed on a clamped face, free on a frictionless platen), with \f$a
       * = 1\f$ for the pulled platen
       * (@p pulled; U the prescribed displacement of step()) and 0 for a
       * platen hinged at rest. With the levers \f$r_d\f$ of the platen's
       * DOFs (\f$X_i - x_h\f$ in y, \f$-(Y_i - y_h)\f$ in x) the rotation
       * \f$\theta\f$ obeys \f$J \ddot\theta = M - c J \dot\theta\f$ with
       * the inertia of the gripped nodes \f$J = \sum_d m_d r_d^2\f$ and the
       * moment of the bar forces on them \f$M = \sum_d r_d f_d\f$, stepped
       * with the nodes (the same half kicks and damping); the hinge does the
       * work \f$-\sum_i \frac12 (f_{y,i}^n + f_{y,i}^{n+1})\,a\,\Delta U\f$
       * (Energies::external_work) and \f$\frac12 J \dot\theta^2\f$ counts
       * as kinetic energy. The DOFs it moves become DofKind::driven. Call
       * before the first step; throws std::invalid_argument if J is not
       * positive.
       */
      void add_tilting_platen(const std::vector<std::uint32_t> &nodes,
                              const double                      hinge_x,
                              const double                      hinge_y,
                              const bool                        pulled,
                              const bool                        carries_x);

      /// Number of tilting platens (add_tilting_platen()).
      std::size_t
      n_platens() const
      {
        return platens.size();
      }

      /// Rotation \f$\theta\f$ [rad] of platen @p p about z
      /// (counter-clockwise positive).
      double
      platen_rotation(const std::size_t p) const
      {
        return platens[p].rotation;
      }

      /// Moment \f$M = \sum_i r_i f_{y,i}\f$ [N m] of the bar forces on
      /// platen @p p about its hinge, at the last force evaluation.
      double
      platen_moment(const std::size_t p) const
      {
        return platens[p].moment;
      }

      /// \f$(\theta, \dot\theta, M)\f$ of every platen, for checkpoints.
      std::vector<double> platen_state() const;

      /// Restore platen_state() (after update_forces()); throws
      /// std::invalid_argument if the size does not match.
      void set_platen_state(const std::vector<double> &state);

      /// The kind of DOF 3 node + component.
      DofKind
      dof_kind(const std::size_t dof) const
      {
        return dofs.kind(dof);
      }

      /**
       * Gershgorin bound of the highest angular frequency [rad/s] over the
       * free DOFs, with the undamaged bar stiffnesses:
       * \f$\omega_{max}^2 \le \max_i \sum_j |K_{ij}| / m_i\f$, where a bar of
       * stiffness k and direction n adds
       * \f$2 k |n_d| (|n_x|+|n_y|+|n_z|)\f$ to the row of each of its end
       * DOFs d.
       */
      double max_frequency_bound() const;

      /// Time step \f$\Delta t\f$ [s] and damping coefficient c [1/s].
      void set_time_step(const double time_step, const double damping);

      /// Time step [s].
      double
      time_step() const
      {
        return dt;
      }

      /**
       * Advance one step: half kick, drift (driven DOFs go to the reference
       * position plus @p next_displacement [m]), new forces, second half
       * kick, and the energy increments.
       *
       * Edits of bar_states() take effect at the first step and at every
       * update_forces().
       */
      void step(const double next_displacement);

      /**
       * As step(), but the second half kick of the velocities,
       * \f$v \leftarrow (v + \tfrac{\Delta t}{2} f/m) / (1 + \tfrac{\Delta
       * t}{2} c)\f$, is left pending: the next step does it in the same pass
       * over the nodes as its own first half kick and drift (one pass
       * instead of two), or complete_step() does it. The results are the
       * same bits as step()'s.
       *
       * While it is pending, #velocity holds \f$v^{n+1/2}\f$ (the velocity
       * after the first half kick), the damping energy lacks the step's
       * terms, and energies() and scalar_state() refuse
       * (std::logic_error); #position and #force are those of the step's
       * end, so bar_force_sum() and bar_counts() may be read. Every call
       * that changes the model (update_forces(), set_time_step(), the DOF
       * kinds, masses, platens, threads' blocks, ranks) and gather_state()
       * complete the step first.
       */
      void step_deferred(const double next_displacement);

      /// Do the second half kick a step_deferred() left pending, with its
      /// damping energy (nothing if none is; collective).
      void complete_step();

      /// False while the second half kick of a step_deferred() is pending.
      bool
      step_completed() const
      {
        return !kick_pending;
      }

      /// Time [s] and number of steps taken.
      double
      time() const
      {
        return current_time;
      }

      /// Sum over @p nodes (in the given order) of component @p axis of the
      /// bar forces on them [N], the same on every rank (collective).
      double bar_force_sum(const std::vector<std::uint32_t> &nodes,
                           const unsigned int                axis) const;

      /// \f$\sum_i w_i f_{axis,i}\f$ over @p nodes in the given order, with
      /// @p weights one per node (empty: all 1) [N times the weight's unit];
      /// the same on every rank (collective).
      double bar_force_sum(const std::vector<std::uint32_t> &nodes,
                           const unsigned int                axis,
                           const std::vector<double>        &weights) const;

      /// Energies at the current step (the elastic, kinetic and fracture
      /// terms are summed here, from the current positions and histories;
      /// collective).
      Energies energies() const;

      /**
       * Ask the next step() or step_deferred() for the bars' elastic
       * energies: by rows of modules the row kernel then sums each row's
       * \f$\frac12 t e\f$ while it has the row in cache, and energies()
       * right after that step takes them instead of its own pass over the
       * bars' positions and states: the same terms in the same order, so
       * the same bits, at a fraction of the cost (doc/performance.md,
       * "Runs to failure"). Without rows, or once anything but energies()
       * and complete_step() has followed that step, energies() computes
       * them itself. The positions must not be changed by hand in between.
       */
      void
      request_energies()
      {
        energies_requested = true;
      }

      /// Bar counts of the last force evaluation (of the whole lattice).
      const BarCounts &
      bar_counts() const
      {
        return counts;
      }

      /**
       * Recompute forces, elastic energy and bar counts, e.g. after
       * positions were set by hand; also takes in the edits of
       * bar_states().
       */
      void update_forces();

      /**
       * Use @p n threads in step(), update_forces() and energies(); 0 (the
       * default) takes OpenMP's default (OMP_NUM_THREADS, else one per
       * core). The results do not depend on it.
       */
      void set_n_threads(const unsigned int n);

      /// The number of threads step() uses.
      unsigned int n_threads() const;

      /**
       * Share the work among the ranks of @p comm (see the class
       * documentation): every rank must hold the same lattice and make the
       * same calls, in the same order, and the positions must be the same
       * on every rank when this is called (as after construction or
       * gather_state()). Throws std::invalid_argument if there are fewer
       * blocks than ranks. Without a call (or with one rank) no MPI
       * function is called.
       */
      void set_communicator(const MPI_Comm comm);

      /// Number of MPI ranks that share the step (1 without
      /// set_communicator()).
      unsigned int
      n_ranks() const
      {
        return static_cast<unsigned int>(ranks.n_ranks());
      }

      /**
       * Wall time [s] this rank has spent in MPI calls of step() and
       * energies() (the exchange of positions, waiting included, and the
       * reductions); 0 on one rank. What overlapping the exchange with
       * interior work could at most save.
       */
      double
      communication_seconds() const
      {
        return ranks.seconds();
      }

      /// The nodes this rank moves, [first, second); all nodes on one rank.
      std::pair<std::size_t, std::size_t> owned_nodes() const;

      /**
       * Make #position, #velocity, #force and the bars' histories
       * (BarStates::kappa()) the state of the whole
       * lattice on every rank (each rank keeps only its own nodes and bars
       * current while stepping). Collective; nothing to do on one rank.
       */
      void gather_state();

      /**
       * Split the nodes into blocks of about @p nodes_per_block consecutive
       * nodes (raised to the bandwidth of the bar list if smaller). Blocks
       * are the units the threads share; the default makes up to 64 blocks
       * of at least four times the bandwidth. Results do not depend on it,
       * except the last bits of energies; it is here for tests and tuning.
       */
      void set_block_size(const std::size_t nodes_per_block);

      /**
       * Compute the bar forces by rows of modules (the structured step, see
       * the class documentation) if @p on and the lattice allows it, else by
       * the bar list. The default is on. The results are the same bits
       * either way; it is here for tests and benchmarks. Call before
       * set_communicator().
       */
      void use_structured_rows(const bool on);

      /// Whether step() computes the bar forces by rows of modules.
      bool
      structured() const
      {
        return rows != nullptr && structured_on;
      }

      /// Number of blocks of the node partition.
      std::size_t
      n_blocks() const
      {
        return partition.n_blocks();
      }

      /// How many nodes past the end of its chunk a bar reaches at most (the
      /// largest \f$b - a\f$ over the sorted bars; one row of nodes in the
      /// structured step): a block receives forces only from this many nodes
      /// of the previous block.
      std::size_t
      bandwidth() const
      {
        return partition.span;
      }

      /// Number of bars computed outside the sorted bar loop (those that
      /// break the order by smaller node, e.g. platen links).
      std::size_t
      n_unsorted_bars() const
      {
        return partition.unsorted_bars.size();
      }

      /// Bytes held by the arrays of this object (not the lattice's).
      std::size_t memory_consumption() const;

      /**
       * The bytes one step reads and writes in main memory if nothing stays
       * in cache, per bar and per node (the model behind the bandwidth
       * bound in doc/performance.md).
       */
      struct Traffic
      {
        /// Bar data read in the bar loop: end nodes and rest length (not by
        /// rows), stiffness, secant factor, elastic limit [bytes per bar].
        std::size_t per_bar;
        /// Node data read and written by the two half kicks, the drift and
        /// the force accumulation, averaged over the nodes [bytes per node].
        double per_node;
      };

      /// The traffic model of step(), by rows (structured()) or by the bar
      /// list.
      Traffic traffic_per_step() const;

      /// The instruction set the vector loops of the step were chosen for
      /// at run time ("avx512", "avx2" or "baseline"; the same bits in each).
      static const char *vector_instruction_set();

      /// The lattice.
      const lattice::Lattice &lattice;

      /// Current coordinates, 3 per node [m].
      std::vector<double> position;
      /// Velocities at the current step, 3 per node [m/s] (0 on fixed and
      /// driven DOFs).
      std::vector<double> velocity;
      /// Bar forces on the nodes at the current position, 3 per node [N].
      std::vector<double> force;

      /// Nodal masses used in the equations of motion [kg] (the lattice's,
      /// unless scale_masses() changed them).
      std::vector<double> mass;

      /// The bars' stiffnesses, strains of the law and histories, and their
      /// edits (BarStates); edits take effect at the first step and at every
      /// update_forces().
      BarStates &
      bar_states()
      {
        return bars;
      }

      /// The bars' stiffnesses, strains of the law and histories.
      const BarStates &
      bar_states() const
      {
        return bars;
      }

    private:
      friend class StepSchedule;

      /// The partial sums of one chunk of nodes (and of its bars).
      struct ChunkSums
      {
        /// \f$c \sum m v^2\f$ at the first half kick of the last step.
        double first_half = 0;
        /// \f$c \sum m v^2\f$ at the two half kicks of the last step, once
        /// its second half kick is done (in its sweep or by complete_step()).
        double damping = 0;
        /// The same for the step before, completed by the last step's
        /// first half kick when a step_deferred() had left it pending.
        double previous_damping = 0;
        /// Bars with \f$\kappa > \varepsilon_p\f$ and with
        /// \f$\kappa \ge \varepsilon_r\f$ (kept up to date by the law).
        std::size_t damaged = 0, broken = 0;
      };

      /// The half kicks kick_chunk() does.
      enum class KickPass
      {
        /// The first half kick and drift.
        first,
        /// The second half kick.
        second,
        /// The last step's second half kick, then this step's first and
        /// the drift, in one pass (a pending kick of step_deferred()).
        both
      };

      /// The bars (their parameters, histories and stored fast-path state).
      BarStates bars;
      /// The chunks and blocks of the nodes.
      NodePartition partition;
      /// The ranks' share of the blocks, their exchange and sums.
      RankExchange ranks;
      /// How the DOFs move; driven DOFs and inverse masses.
      DofTable dofs;
      /// The tilting platens (add_tilting_platen()).
      loading::TiltingPlatens platens;
      /// Which thread does what when (team_forces()).
      StepSchedule schedule;

      /// Cut the nodes into chunks and blocks of about
      /// #block_size_requested nodes and lay out all that follows them: the
      /// bars' stored state, the halo buffers and partial sums, the ranks'
      /// blocks and exchanges (throws std::invalid_argument if there are
      /// fewer blocks than ranks); the DOF tables become stale.
      void repartition();

      /// Rebuild the DOF tables the step reads after the kinds, masses or
      /// partition changed: whether the step is in plane strain, the driven
      /// DOFs (DofTable::list_driven_dofs()) and the inverse masses
      /// (DofTable::cache_inverse_masses()).
      void refresh_dof_tables();

      /// Recompute the secant factors, elastic limits and state counts from
      /// the bars' kappa, eps_p, eps_r.
      void refresh_bar_states();

      /// First half kick with explicit damping, drift and the driven DOFs
      /// (to their targets) of chunk @p c; its damping partial sum.
      void kick_drift_chunk(const std::size_t c);

      /// The half kicks @p pass of the nodes of chunk @p c; returns
      /// \f$c \sum m v^2\f$ before the first, after the second, or between
      /// them [kg m^2 / s^3].
      double kick_chunk(const std::size_t c, const KickPass pass);

      /// Sum the bar counts of the chunks into #counts.
      void count_bars();

      /// #counts from the damaged and broken sorted bars of the whole
      /// lattice and the unsorted ones.
      void set_counts(const double sorted_damaged, const double sorted_broken);

      /// The bar loop of chunk @p c; the b-side forces on nodes at or past
      /// @p node_end go to @p halo (indexed from node_end), or nowhere if
      /// @p halo is null. With @p scatter_a false only those are written
      /// (lattice_forces.cc).
      void chunk_bar_loop(const std::size_t c,
                          const std::size_t node_end,
                          double           *halo,
                          const bool        scatter_a,
                          ChunkSums        &sums);

      /// Where the secant factor and elastic limit of sorted bar @p b of
      /// chunk @p c are kept: @p b itself, or its slot in the structured
      /// step.
      std::size_t
      state_slot(const std::size_t c, const std::size_t b) const
      {
        return structured() ? rows->slot(c, b) : b;
      }

      /// The structured bar loop of chunk (row) @p c; the arguments as for
      /// chunk_bar_loop().
      void row_bar_loop(const std::size_t c,
                        const std::size_t node_end,
                        double           *halo,
                        const bool        scatter_a,
                        ChunkSums        &sums);

      /// The moments of the platens from the present forces (collective).
      void update_platen_moments();
      /// The last step was a step_deferred(): its second half kick is due.
      bool kick_pending = false;
      /// The platens' damping energy of a deferred step [J], added after the
      /// nodes' when the step is completed.
      double pending_platen_damping = 0.0;
      /// Add a completed step's damping energy: the nodes' @p nodes [J],
      /// then the platens'.
      void add_completed_damping(const double nodes);
      /// Throw std::logic_error naming @p what if a second half kick is due.
      void require_completed_step(const char *what) const;
      /// The stepping of step() and step_deferred().
      void        advance(const double next_displacement, const StepMode mode);
      double      dt            = 0.0;
      double      damping_coeff = 0.0;
      double      current_time  = 0.0;
      double      displacement  = 0.0;
      std::size_t n_steps_taken = 0;
      /// request_energies(): the next step sums each row's elastic energy
      /// into row_elastic (per chunk, this rank's rows); valid until the
      /// next step or update_forces().
      bool                energies_requested = false;
      std::vector<double> row_elastic;
      bool                row_elastic_valid = false;
      /// Set during a step that sums them (row_bar_loop()).
      bool         summing_row_energies = false;
      unsigned int requested_threads    = 0;
      Energies     work;
      BarCounts    counts;

      /// The structured step: the rows of the lattice (null if it is not a
      /// full n_x x n_y x 1 lattice) and whether to use them.
      std::unique_ptr<StructuredRows> rows;
      bool                            structured_on = true;
      /// By rows, and every module node's z fixed at its reference: each
      /// bar family has one dz (StructuredRows::Row::plane_strain). Set by
      /// check_plane_strain() at update_forces() and when the DOF kinds
      /// change.
      bool plane_strain = false;
      void check_plane_strain();
      /// The argument of the last set_block_size() (0: the default).
      std::size_t block_size_requested = 0;
      /// Per block, the forces its bars put on the first
      /// NodePartition::span nodes of the next block, 3 per node.
      std::vector<double> halo;
      /// Partial sums per chunk, and per chunk of unsorted bars.
      std::vector<ChunkSums> chunk_sums, unsorted_sums;
      /// The unsorted bars' forces (3 each, added to the first node and
      /// subtracted from the second).
      std::vector<double> unsorted_force;
      /// Per block partial sums of a step (reused).
      std::vector<double> block_partials;

    public:
      /**
       * The scalars of the state that are not in the public arrays, for
       * checkpoints (output/checkpoint.h): with #position, #velocity, #force
       * and the bars' kappa they are the whole state of a run; bar counts and
       * elastic energy follow from update_forces().
       */
      struct ScalarState
      {
        /// Time [s].
        double time = 0.0;
        /// Displacement of the driven DOFs [m].
        double displacement = 0.0;
        /// External work so far [J] (Energies::external_work).
        double external_work = 0.0;
        /// Work of the damping forces so far [J] (Energies::damping).
        double damping = 0.0;
      };

      /// The current ScalarState (lattice_dynamics_checkpoint.cc).
      ScalarState scalar_state() const;

      /// Restore @p state, saved by scalar_state(). Restore #position,
      /// #velocity and the bars' kappa (BarStates::kappa_in_place()) too,
      /// then call update_forces() (and restore #force) before the next
      /// step().
      void set_scalar_state(const ScalarState &state);
    };

    // In the header so that the schedule's per-chunk second half kicks
    // inline it, as they did before the split.
    inline double
    LatticeDynamics::kick_chunk(const std::size_t c, const KickPass pass)
    {
      const std::size_t n0 = c * partition.chunk_nodes;
      const std::size_t n1
        = std::min(lattice.n_nodes(), n0 + partition.chunk_nodes);
      const double h = 0.5 * dt;
      const Kick   kick{3 * (n1 - n0),
                      position.data() + 3 * n0,
                      velocity.data() + 3 * n0,
                      force.data() + 3 * n0,
                      dofs.stored_inverse_mass(c),
                      mass.data() + n0,
                      h,
                      damping_coeff,
                      dt,
                      1.0 / (1.0 + h * damping_coeff),
                      dofs.chunk_free[c]};
      const auto   kernel = pass == KickPass::first ? step_kernels.kick_drift
                            : pass == KickPass::second
                              ? step_kernels.second_kick
                              : step_kernels.pending_kick_drift;
      return damping_coeff * kernel(kick);
    }
  } // namespace time_integration
} // namespace ldemfem

#endif
