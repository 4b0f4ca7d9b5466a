#include <ldemfem/core/coupling_band.h>
#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/fe/elastic_far_field.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

namespace ldemfem
{
  namespace coupling
  {
    using time_integration::DofKind;
    using time_integration::Energies;

    namespace
    {
      /// n with n L = @p length, or an InputError naming @p name.
      long
      modules_in(const double length, const double L, const char *name)
      {
        const long n = std::lround(length / L);
        if (std::abs(n * L - length) > 1e-9 * L)
        {
          std::ostringstream msg;
          msg << name << " = " << length
              << " m must be a whole multiple of Lattice/Module size = " << L
              << " m";
          throw InputError(msg.str());
        }
        return n;
      }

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

    HybridGeometry
    HybridGeometry::from(const Parameters &prm)
    {
      HybridGeometry g;
      g.width                 = prm.specimen.width;
      g.height                = prm.specimen.height;
      g.thickness             = prm.specimen.thickness;
      g.module_size           = prm.lattice.module_size;
      const CouplingBand band = coupling_band(prm);
      g.lattice_height        = band.lattice_height;
      g.overlap_width         = band.overlap_width;
      const double L          = g.module_size;
      if (!band.hybrid)
        throw InputError("Coupling/Lattice height = 0: " + band.reason);
      if (prm.specimen.shape != SpecimenParameters::Shape::prism)
        throw InputError("Coupling/Enabled: the hybrid model needs "
                         "Specimen/Shape = prism");
      const unsigned int dim = prm.coupling.far_field_dimension;
      if (dim != 2 && dim != 3)
        throw InputError("Coupling/Far field dimension = " + std::to_string(dim)
                         + " must be 2 or 3");
      if (dim == 2 && !prm.specimen.plane_strain)
        throw InputError("Coupling/Far field dimension = 2 is a plane-strain "
                         "far field: it needs Specimen/Plane strain = true");
      // A given band or overlap must be whole modules (an automatic one
      // is).
      if (!band.automatic_band)
        modules_in(prm.coupling.lattice_height, L, "Coupling/Lattice height");
      if (!band.automatic_overlap)
        modules_in(prm.coupling.overlap_width, L, "Coupling/Overlap width");
      const long n_h = band.band_modules;
      const long n_w = band.overlap_modules;
      const long n_H = modules_in(g.height, L, "Specimen/Height");
      if (n_w < 1 || 2 * n_w > n_h)
      {
        std::ostringstream msg;
        msg << "Coupling/Overlap width = " << g.overlap_width
            << " m must be at least one module and at most half of "
               "Coupling/Lattice height = "
            << g.lattice_height << " m";
        throw InputError(msg.str());
      }
      if ((n_H - n_h) % 2 != 0 || (n_H - n_h) / 2 < 1)
      {
        std::ostringstream msg;
        msg << "Coupling/Lattice height = " << g.lattice_height
            << " m: Specimen/Height = " << g.height
            << " m minus Lattice height must be a positive even number of "
               "modules (a far field of at least one module above and "
               "below the lattice band)";
        throw InputError(msg.str());
      }
      g.lattice_bottom = 0.5 * (n_H - n_h) * L;
      return g;
    }

    lattice::ModuleGrid
    HybridGeometry::lattice_grid() const
    {
      lattice::ModuleGrid grid;
      grid.n_x         = std::lround(width / module_size);
      grid.n_y         = std::lround(lattice_height / module_size);
      grid.n_z         = std::lround(thickness / module_size);
      grid.module_size = module_size;
      return grid;
    }

    double
    HybridGeometry::alpha(const double y) const
    {
      const double y0 = lattice_bottom, y1 = y0 + lattice_height;
      const double w = overlap_width;
      if (y <= y0 || y >= y1)
        return 0.0;
      if (y < y0 + w)
        return (y - y0) / w;
      if (y > y1 - w)
        return (y1 - y) / w;
      return 1.0;
    }

    bool
    HybridGeometry::in_overlap(const double y) const
    {
      const double tol = 1e-9 * module_size;
      const double y0 = lattice_bottom, y1 = y0 + lattice_height;
      return (y >= y0 - tol && y <= y0 + overlap_width + tol)
             || (y >= y1 - overlap_width - tol && y <= y1 + tol);
    }

    class HybridModel::Impl
    {
    public:
      Impl(const Parameters                  &prm,
           time_integration::LatticeDynamics &dynamics,
           const HybridOptions               &options,
           const MPI_Comm                     communicator);

      void weight_lattice();
      void make_far_fields(const Parameters &prm);
      void bridge();

      /// Specimen coordinates of lattice node n.
      std::array<double, 3>
      node_position(const std::size_t n) const
      {
        const std::vector<double> &X = dyn.lattice.reference_position;
        return {{X[3 * n], X[3 * n + 1] + geom.lattice_bottom, X[3 * n + 2]}};
      }

      HybridGeometry                               geom;
      HybridOptions                                options;
      time_integration::LatticeDynamics           &dyn;
      MPI_Comm                                     mpi_communicator;
      std::array<std::unique_ptr<fe::FarField>, 2> far;
      std::array<std::vector<std::uint32_t>, 2>    bridged;
      /// The bridged nodes of both overlaps, ascending.
      std::vector<std::uint32_t>              all_bridged;
      std::array<std::vector<std::size_t>, 2> rows;
      /// N per overlap, its columns numbered 0, 1, ... in the order the
      /// FE DOFs first appear (by point, the same on any partition).
      std::array<std::vector<MatrixEntry>, 2> interpolation;
      /// The global FE DOF of each column of N, and the pairs (column,
      /// local index) of the columns this rank owns.
      std::array<std::vector<fe::global_dof_index>, 2> columns;
      std::array<std::vector<std::pair<std::size_t, std::size_t>>, 2>
                                                     owned_columns;
      std::array<std::unique_ptr<BridgingDomain>, 2> constraint;
      /// FE values on the columns of N, on every rank: velocities and
      /// displacements (gather_state()), and others (gather_columns()).
      std::array<std::vector<double>, 2> column_velocity, column_displacement,
        column_values;
      /// gather_state(): per rank, how many doubles it sends, and the
      /// columns (overlap, column) it owns and the bridged nodes (a range
      /// of all_bridged) it moves, in the order it sends them.
      std::vector<int> gather_count, gather_first;
      std::vector<std::pair<unsigned int, std::size_t>> columns_by_rank;
      std::vector<std::size_t>                          columns_first;
      std::vector<std::array<std::size_t, 2>>           bridged_by_rank;
      std::vector<double> send_buffer, receive_buffer;
      /// Work of the constraint forces [J] and kinetic energy removed by the
      /// velocity corrections [J] (a diagnostic).
      double constraint_work = 0, correction_energy = 0;
      /// Damping coefficient c [1/s].
      double damping = 0;
      /// See HybridModel::step_seconds().
      std::array<double, 3> seconds{{0, 0, 0}};
      /// Damping work of the lattice and the FE not counted by their steps
      /// [J] (see correct_velocities()).
      std::array<double, 2> damping_correction{{0, 0}};

      /// After a correction (or a state set by hand): the work of the
      /// constraint forces over the step, then those forces added to the
      /// force arrays for the next first half kick.
      void constrain_forces();

      /// @p values on the columns of N of overlap @p o, on every rank: each
      /// value from the rank that owns it (a sum over the ranks with one
      /// nonzero term, so exact) [the unit of @p values].
      std::vector<double> &
      gather_columns(const unsigned int                           o,
                     const dealii::TrilinosWrappers::MPI::Vector &values);

      /// Plan gather_state() (after bridge()).
      void plan_gather();

      /**
       * Make the FE velocities and displacements on the columns of N
       * (column_velocity, column_displacement) and the lattice's positions
       * and velocities of the bridged nodes current on every rank, each
       * value from the rank that owns it: one MPI_Allgatherv. Collective.
       */
      void gather_state();

      /// The multipliers of both overlaps [kg m/s], where each starts, and
      /// for MPI_Allgatherv how many each rank sends and from where.
      std::vector<double> multipliers;
      std::array<int, 2>  multipliers_first{{0, 0}};
      std::vector<int>    multipliers_count, multipliers_offset;

      /**
       * #multipliers of the current velocities (after gather_state()): the
       * lower overlap's solved on the first rank, the upper's on the last,
       * then gathered (MPI_Allgatherv), so every rank has both and each
       * solve runs on one rank. Collective.
       */
      void solve_multipliers();

      /// Whether the far fields are shared among several ranks.
      bool
      distributed() const
      {
        return dealii::Utilities::MPI::n_mpi_processes(mpi_communicator) > 1;
      }
    };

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
    HybridModel::Impl::plan_gather()
    {
      const unsigned int n_ranks
        = dealii::Utilities::MPI::n_mpi_processes(mpi_communicator);
      // The columns this rank owns, and its bridged nodes: those it moves
      // if the lattice is shared among the ranks, else none (every rank
      // moves all).
      std::vector<std::pair<unsigned int, std::size_t>> mine;
      for (unsigned int o = 0; o < 2; ++o)
        for (const auto &[k, i] : owned_columns[o])
          mine.emplace_back(o, k);
      std::array<std::size_t, 2> my_nodes{{0, 0}};
      if (dyn.n_ranks() > 1)
        for (unsigned int e = 0; e < 2; ++e)
          my_nodes[e] = std::lower_bound(all_bridged.begin(),
                                         all_bridged.end(),
                                         e == 0 ? dyn.owned_nodes().first
                                                : dyn.owned_nodes().second)
                        - all_bridged.begin();
      const auto all_columns
        = dealii::Utilities::MPI::all_gather(mpi_communicator, mine);
      bridged_by_rank
        = dealii::Utilities::MPI::all_gather(mpi_communicator, my_nodes);
      columns_by_rank.clear();
      columns_first.assign(1, 0);
      gather_count.assign(n_ranks, 0);
      gather_first.assign(n_ranks, 0);
      for (unsigned int r = 0; r < n_ranks; ++r)
      {
        columns_by_rank.insert(columns_by_rank.end(),
                               all_columns[r].begin(),
                               all_columns[r].end());
        columns_first.push_back(columns_by_rank.size());
        gather_count[r] = static_cast<int>(
          2 * all_columns[r].size()
          + 6 * (bridged_by_rank[r][1] - bridged_by_rank[r][0]));
        if (r > 0)
          gather_first[r] = gather_first[r - 1] + gather_count[r - 1];
      }
      for (unsigned int o = 0; o < 2; ++o)
      {
        column_velocity[o].assign(columns[o].size(), 0.0);
        column_displacement[o].assign(columns[o].size(), 0.0);
      }
      receive_buffer.resize(gather_first.back() + gather_count.back());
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

    HybridModel::Impl::Impl(const Parameters                  &prm,
                            time_integration::LatticeDynamics &dynamics,
                            const HybridOptions               &options,
                            const MPI_Comm                     communicator)
      : geom(HybridGeometry::from(prm))
      , options(options)
      , dyn(dynamics)
      , mpi_communicator(communicator)
    {
      const lattice::ModuleGrid want = geom.lattice_grid();
      const lattice::ModuleGrid have = dyn.lattice.grid();
      if (want.n_x != have.n_x || want.n_y != have.n_y || want.n_z != have.n_z
          || std::abs(want.module_size - have.module_size)
               > 1e-12 * want.module_size)
        throw std::invalid_argument(
          "HybridModel: the lattice is not the band of "
          "HybridGeometry::lattice_grid()");
      if (dyn.time() != 0.0)
        throw std::invalid_argument("HybridModel: the dynamics must be fresh");
      weight_lattice();
      make_far_fields(prm);
      bridge();
      dyn.update_forces();
      gather_state();
      constrain_forces(); // records the start; no force at rest
    }

    void
    HybridModel::Impl::weight_lattice()
    {
      const lattice::Lattice &lat     = dyn.lattice;
      const std::size_t       n_nodes = lat.n_nodes();
      std::vector<bool>       is_bridged(n_nodes);
      for (std::size_t n = 0; n < n_nodes; ++n)
      {
        const double y = node_position(n)[1];
        is_bridged[n]  = geom.in_overlap(y);
        if (is_bridged[n])
          bridged[y < geom.lattice_bottom + 0.5 * geom.lattice_height ? 0 : 1]
            .push_back(n);
      }

      // Bars: stiffness times alpha at the midpoint; elastic in the overlap.
      for (std::size_t b = 0; b < lat.n_bars(); ++b)
      {
        const std::uint32_t a = lat.bar_nodes[2 * b];
        const std::uint32_t c = lat.bar_nodes[2 * b + 1];
        const double        a_mid
          = geom.alpha(0.5 * (node_position(a)[1] + node_position(c)[1]));
        dyn.bar_states().scale_stiffness(b, a_mid);
        if (a_mid < 1.0 || is_bridged[a] || is_bridged[c])
          dyn.bar_states().make_elastic(b);
      }

      // Masses: each module's share, weighted where the share lies.
      const lattice::ModuleGrid &g = lat.grid();
      std::vector<double>        weighted(n_nodes, 0.0), plain(n_nodes, 0.0);
      for (unsigned int k = 0; k < g.n_z; ++k)
        for (unsigned int j = 0; j < g.n_y; ++j)
          for (unsigned int i = 0; i < g.n_x; ++i)
          {
            const std::uint32_t c   = lat.centre_node(i, j, k);
            const double        y_c = node_position(c)[1];
            weighted[c] += 0.5 * geom.alpha(y_c);
            plain[c] += 0.5;
            for (unsigned int corner = 0; corner < 8; ++corner)
            {
              const std::uint32_t n = lat.corner_node(i + (corner & 1),
                                                      j + (corner >> 1 & 1),
                                                      k + (corner >> 2));
              weighted[n]
                += geom.alpha(0.5 * (node_position(n)[1] + y_c)) / 16.0;
              plain[n] += 1.0 / 16.0;
            }
          }
      std::vector<double> scale(n_nodes);
      for (std::size_t n = 0; n < n_nodes; ++n)
        scale[n] = std::max(weighted[n] / plain[n], options.weight_floor);
      dyn.scale_masses(scale);
    }

    void
    HybridModel::Impl::make_far_fields(const Parameters &prm)
    {
      const lattice::Lattice &lat = dyn.lattice;
      const double            tol = 1e-9 * geom.module_size;
      for (std::size_t n = 0; n < lat.n_nodes(); ++n)
      {
        if (prm.specimen.plane_strain)
          dyn.set_dof_kind(n, 2, DofKind::fixed);
        const double x = lat.reference_position[3 * n];
        if (options.lateral_rollers && (x < tol || x > geom.width - tol))
          dyn.set_dof_kind(n, 0, DofKind::fixed);
      }

      // Grips/Lateral restraint on the FE faces, as loading::
      // apply_fixed_grips() does it on the lattice's: true clamps both,
      // false lets both slide (the middle held), lower clamps the lower
      // face and lets the upper one slide everywhere.
      using Restraint               = GripParameters::LateralRestraint;
      const Restraint    restraint  = prm.grips.lateral_restraint;
      const fe::FaceSlip lower_slip = restraint == Restraint::none
                                        ? fe::FaceSlip::sliding
                                        : fe::FaceSlip::clamped;
      const fe::FaceSlip upper_slip = restraint == Restraint::none
                                        ? fe::FaceSlip::sliding
                                        : (restraint == Restraint::lower_face
                                             ? fe::FaceSlip::sliding_unpinned
                                             : fe::FaceSlip::clamped);

      // Grips/Type = rotating: each outer face a platen hinged at its middle.
      const bool rotating = prm.grips.type == "rotating";

      fe::FarFieldSettings s;
      s.width                = geom.width;
      s.thickness            = geom.thickness;
      s.cell_size            = geom.module_size;
      s.growth               = options.fe_growth;
      s.max_cell_size        = options.fe_max_cell_size;
      s.degree               = options.fe_degree;
      s.youngs_modulus       = prm.material.youngs_modulus;
      s.poissons_ratio       = prm.material.poissons_ratio;
      s.density              = prm.material.density;
      s.plane_strain         = prm.specimen.plane_strain;
      s.lateral_rollers      = options.lateral_rollers;
      s.damage               = options.far_field_damage;
      s.damage_interval      = prm.coupling.damage_update_interval;
      s.damage_tolerance     = prm.coupling.damage_tolerance;
      const HybridGeometry g = geom;
      s.weight               = [g](const double y) { return 1.0 - g.alpha(y); };

      const unsigned int dim  = prm.coupling.far_field_dimension;
      auto               make = [&](const fe::FarFieldSettings &settings)
        -> std::unique_ptr<fe::FarField>
      {
        if (dim == 2)
          return std::make_unique<fe::ElasticFarField<2>>(settings,
                                                          mpi_communicator);
        return std::make_unique<fe::ElasticFarField<3>>(settings,
                                                        mpi_communicator);
      };
      const double y0 = geom.lattice_bottom, w = geom.overlap_width;
      const double y1 = y0 + geom.lattice_height;
      s.y_bottom      = 0.0;
      s.y_top         = y0 + w;
      s.fine_bottom   = y0;
      s.fine_top      = y0 + w;
      s.bottom        = fe::FaceLoad::fixed;
      s.top           = fe::FaceLoad::free;
      s.bottom_slip   = lower_slip;
      s.bottom_hinged = rotating;
      far[0]          = make(s);

      s.y_bottom      = y1 - w;
      s.y_top         = geom.height;
      s.fine_bottom   = y1 - w;
      s.fine_top      = y1;
      s.bottom        = fe::FaceLoad::free;
      s.top           = fe::FaceLoad::driven;
      s.bottom_slip   = fe::FaceSlip::clamped;
      s.top_slip      = upper_slip;
      s.bottom_hinged = false;
      s.top_hinged    = rotating;
      far[1]          = make(s);
    }

    void
    HybridModel::Impl::bridge()
    {
      std::vector<double> lattice_inverse_mass(dyn.lattice.n_dofs());
      for (std::size_t i = 0; i < lattice_inverse_mass.size(); ++i)
        lattice_inverse_mass[i]
          = dyn.dof_kind(i) == DofKind::free ? 1.0 / dyn.mass[i / 3] : 0.0;

      for (unsigned int o = 0; o < 2; ++o)
      {
        std::vector<std::array<double, 3>> points;
        rows[o].clear();
        for (const std::uint32_t n : bridged[o])
        {
          points.push_back(node_position(n));
          for (unsigned int d = 0; d < 3; ++d)
            rows[o].push_back(3 * std::size_t(n) + d);
        }
        // Every rank has all entries (global DOFs); number the columns.
        const dealii::IndexSet &owned = far[o]->locally_owned_dofs();
        std::map<fe::global_dof_index, std::size_t> column_of;
        interpolation[o].clear();
        columns[o].clear();
        owned_columns[o].clear();
        for (const fe::InterpolationEntry &e : far[o]->interpolation_at(points))
        {
          const auto [it, is_new] = column_of.emplace(e.dof, columns[o].size());
          if (is_new)
          {
            if (owned.is_element(e.dof))
              owned_columns[o].emplace_back(columns[o].size(),
                                            owned.index_within_set(e.dof));
            columns[o].push_back(e.dof);
          }
          interpolation[o].push_back(
            {3 * e.point + e.component, it->second, e.value});
        }
        dealii::TrilinosWrappers::MPI::Vector fe_inverse_mass(
          far[o]->locally_owned_dofs(), mpi_communicator);
        std::copy(far[o]->inverse_mass.begin(),
                  far[o]->inverse_mass.end(),
                  fe_inverse_mass.begin());
        constraint[o]
          = std::make_unique<BridgingDomain>(rows[o],
                                             lattice_inverse_mass,
                                             interpolation[o],
                                             gather_columns(o, fe_inverse_mass),
                                             options.solver);
      }
      all_bridged = bridged[0];
      all_bridged.insert(all_bridged.end(),
                         bridged[1].begin(),
                         bridged[1].end());
      std::sort(all_bridged.begin(), all_bridged.end());
      plan_gather();
    }

    HybridModel::HybridModel(const Parameters                  &prm,
                             time_integration::LatticeDynamics &dynamics,
                             const HybridOptions               &options,
                             const MPI_Comm                     communicator)
      : impl(std::make_unique<Impl>(prm, dynamics, options, communicator))
    {
    }

    HybridModel::~HybridModel() = default;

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

    namespace
    {
      using Triplet = Eigen::Triplet<double>;
      using SpMat   = Eigen::SparseMatrix<double>;
    } // namespace

    /**
     * The linear coupled system on the reference configuration: all DOFs
     * (lattice, far field 0, far field 1) = P (unknowns, grip), where the
     * unknowns are the free FE DOFs and the free lattice DOFs that are not
     * bridged, a bridged free lattice DOF is N times the FE DOFs (the
     * constraint u_lat = N u_fe), and the last column is the displacement
     * of the driven FE DOFs. K is block diagonal: the weighted lattice
     * (k n n^T per bar) and the two weighted far fields.
     */
    struct HybridModel::ReducedSystem
    {
      SpMat                            P, K_lattice, K;
      long                             n_unknowns = 0;
      std::size_t                      n_lattice = 0, n_fe0 = 0;
      std::array<std::vector<long>, 2> fe_index;
      std::vector<long>                lattice_index;
      /// The column of each far field's platen rotation (rotating grips:
      /// the lower one's lower face, the upper one's upper face); -1 where
      /// there is none.
      std::array<long, 2> platen_column{{-1, -1}};

      std::size_t
      fe_row(const unsigned int o, const std::size_t i) const
      {
        return n_lattice + (o == 0 ? 0 : n_fe0) + i;
      }
    };

    HybridModel::ReducedSystem
    HybridModel::reduced_system() const
    {
      if (impl->distributed())
        throw std::logic_error("HybridModel: the static solves of the tests "
                               "run on one MPI rank");
      const auto             &dyn = impl->dyn;
      const lattice::Lattice &lat = dyn.lattice;
      ReducedSystem           S;
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto &f = *impl->far[o];
        S.fe_index[o].assign(f.inverse_mass.size(), -1);
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
          if (f.dof_kind(i) == DofKind::free)
            S.fe_index[o][i] = S.n_unknowns++;
      }
      std::vector<bool> bridged_dof(lat.n_dofs(), false);
      for (unsigned int o = 0; o < 2; ++o)
        for (const std::size_t i : impl->rows[o])
          bridged_dof[i] = true;
      S.lattice_index.assign(lat.n_dofs(), -1);
      for (std::size_t i = 0; i < lat.n_dofs(); ++i)
        if (dyn.dof_kind(i) == DofKind::free && !bridged_dof[i])
          S.lattice_index[i] = S.n_unknowns++;
      // One rotation per tilting platen (at most one per far field: the
      // lower one's lower face, the upper one's upper face).
      for (unsigned int o = 0; o < 2; ++o)
        if (impl->far[o]->n_platens() > 0)
          S.platen_column[o] = S.n_unknowns++;
      const long one = S.n_unknowns;
      // Where each driven FE DOF's motion is (fe::FarField::driven_motions()).
      std::array<std::map<std::size_t, std::size_t>, 2> driven_index;
      for (unsigned int o = 0; o < 2; ++o)
        for (std::size_t k = 0; k < impl->far[o]->driven_motions().size(); ++k)
          driven_index[o][impl->far[o]->driven_motions()[k].dof] = k;

      S.n_lattice                = lat.n_dofs();
      S.n_fe0                    = S.fe_index[0].size();
      const std::size_t    n_all = S.n_lattice + S.n_fe0 + S.fe_index[1].size();
      std::vector<Triplet> p;
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto &f = *impl->far[o];
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
          if (S.fe_index[o][i] >= 0)
            p.emplace_back(S.fe_row(o, i), S.fe_index[o][i], 1.0);
        // A driven DOF moves as a U + r theta (u = U off a platen).
        for (const auto &m : f.driven_motions())
        {
          if (m.factor != 0.0)
            p.emplace_back(S.fe_row(o, m.dof), one, m.factor);
          if (m.platen != fe::FarField::no_platen)
            p.emplace_back(S.fe_row(o, m.dof), S.platen_column[o], m.lever);
        }
        for (const MatrixEntry &e : impl->interpolation[o])
        {
          const std::size_t i = impl->rows[o][e.row];
          if (dyn.dof_kind(i) != DofKind::free)
            continue;
          const std::size_t j = impl->columns[o][e.column]; // one rank
          if (S.fe_index[o][j] >= 0)
            p.emplace_back(i, S.fe_index[o][j], e.value);
          else if (f.dof_kind(j) == DofKind::driven)
          {
            const auto &m = f.driven_motions()[driven_index[o].at(j)];
            if (m.factor != 0.0)
              p.emplace_back(i, one, e.value * m.factor);
            if (m.platen != fe::FarField::no_platen)
              p.emplace_back(i, S.platen_column[o], e.value * m.lever);
          }
        }
      }
      for (std::size_t i = 0; i < S.n_lattice; ++i)
        if (S.lattice_index[i] >= 0)
          p.emplace_back(i, S.lattice_index[i], 1.0);
      S.P.resize(n_all, S.n_unknowns + 1);
      S.P.setFromTriplets(p.begin(), p.end());

      std::vector<Triplet> k;
      for (std::size_t b = 0; b < lat.n_bars(); ++b)
      {
        const std::size_t a = lat.bar_nodes[2 * b];
        const std::size_t c = lat.bar_nodes[2 * b + 1];
        double            n[3];
        for (unsigned int d = 0; d < 3; ++d)
          n[d] = (lat.reference_position[3 * c + d]
                  - lat.reference_position[3 * a + d])
                 / lat.rest_length(b);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
          {
            const double v = dyn.bar_states().stiffness()[b] * n[i] * n[j];
            k.emplace_back(3 * a + i, 3 * a + j, v);
            k.emplace_back(3 * c + i, 3 * c + j, v);
            k.emplace_back(3 * a + i, 3 * c + j, -v);
            k.emplace_back(3 * c + i, 3 * a + j, -v);
          }
      }
      S.K_lattice.resize(n_all, n_all);
      S.K_lattice.setFromTriplets(k.begin(), k.end());
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto              &f = *impl->far[o];
        std::vector<std::size_t> columns;
        std::vector<double>      values;
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
        {
          f.stiffness_row(i, columns, values);
          for (std::size_t j = 0; j < columns.size(); ++j)
            k.emplace_back(S.fe_row(o, i), S.fe_row(o, columns[j]), values[j]);
        }
      }
      S.K.resize(n_all, n_all);
      S.K.setFromTriplets(k.begin(), k.end());
      return S;
    }

    std::pair<double, std::array<double, 2>>
    HybridModel::static_solve() const
    {
      const ReducedSystem          S   = reduced_system();
      const long                   n   = S.n_unknowns;
      const SpMat                  R   = S.P.transpose() * S.K * S.P;
      const SpMat                  A   = R.topLeftCorner(n, n);
      const Eigen::VectorXd        rhs = -R.block(0, n, n, 1).toDense();
      Eigen::SimplicialLDLT<SpMat> solver(A);
      if (solver.info() != Eigen::Success)
        throw std::runtime_error("HybridModel: static solve failed");
      Eigen::VectorXd x(n + 1);
      x.head(n)                      = solver.solve(rhs);
      x[n]                           = 1.0;
      const Eigen::VectorXd force    = -(S.K * (S.P * x));
      double                reaction = 0.0;
      for (const std::size_t i :
           impl->far[0]->face_dof_indices(fe::Face::bottom, 1))
        reaction += force[S.fe_row(0, i)];
      std::array<double, 2> rotation{{0.0, 0.0}};
      for (unsigned int o = 0; o < 2; ++o)
        if (S.platen_column[o] >= 0)
          rotation[o] = x[S.platen_column[o]];
      return {reaction, rotation};
    }

    double
    HybridModel::static_stiffness() const
    {
      return static_solve().first;
    }

    std::array<double, 2>
    HybridModel::static_platen_rotations() const
    {
      return static_solve().second;
    }

    std::size_t
    HybridModel::n_platens() const
    {
      return impl->far[0]->n_platens() + impl->far[1]->n_platens();
    }

    double
    HybridModel::far_field_strain() const
    {
      return std::max(impl->far[0]->largest_principal_strain(),
                      impl->far[1]->largest_principal_strain());
    }

    double
    HybridModel::platen_rotation(const std::size_t p) const
    {
      const fe::FarField &f = *impl->far.at(p);
      if (f.n_platens() == 0)
        throw std::out_of_range("HybridModel: no platen " + std::to_string(p));
      return f.platen_rotation(0);
    }

    std::array<double, 2>
    HybridModel::linear_force_residual() const
    {
      const ReducedSystem S   = reduced_system();
      const auto         &dyn = impl->dyn;
      Eigen::VectorXd     x   = Eigen::VectorXd::Zero(S.n_unknowns + 1);
      for (std::size_t i = 0; i < S.n_lattice; ++i)
        if (S.lattice_index[i] >= 0)
          x[S.lattice_index[i]]
            = dyn.position[i] - dyn.lattice.reference_position[i];
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto   &f = *impl->far[o];
        const double *u = f.displacement.begin();
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
          if (S.fe_index[o][i] >= 0)
            x[S.fe_index[o][i]] = u[i];
        // The grip's U from a DOF it moves, u = a U + r theta; the
        // platens' rotations.
        for (const auto &m : f.driven_motions())
          if (m.platen == fe::FarField::no_platen)
            x[S.n_unknowns] = u[m.dof];
          else if (m.factor != 0.0)
            x[S.n_unknowns]
              = (u[m.dof] - m.lever * f.platen_rotation(m.platen)) / m.factor;
        if (S.platen_column[o] >= 0)
          x[S.platen_column[o]] = f.platen_rotation(0);
      }
      const Eigen::VectorXd all = S.P * x;
      const Eigen::VectorXd r   = S.P.transpose() * (S.K * all);
      const Eigen::VectorXd l   = S.P.transpose() * (S.K_lattice * all);
      return {{r.head(S.n_unknowns).cwiseAbs().maxCoeff(),
               l.head(S.n_unknowns).cwiseAbs().maxCoeff()}};
    }

    const fe::FarField &
    HybridModel::far_field(const unsigned int which) const
    {
      return *impl->far.at(which);
    }
  } // namespace coupling
} // namespace ldemfem
