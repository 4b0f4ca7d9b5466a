#include <ldemfem/coupling/hybrid_model_impl.h>
#include <ldemfem/fe/elastic_far_field.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

/**
 * @file
 * HybridModel's set-up (the order of doc/hybrid.md and of HybridModel's
 * class documentation): the lattice's weighted masses, the two far
 * fields, the bridging domains and the plan of the exchange of the
 * bridged values.
 */

namespace ldemfem
{
  namespace coupling
  {
    using time_integration::DofKind;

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

    HybridModel::HybridModel(const Parameters                  &prm,
                             time_integration::LatticeDynamics &dynamics,
                             const HybridOptions               &options,
                             const MPI_Comm                     communicator)
      : impl(std::make_unique<Impl>(prm, dynamics, options, communicator))
    {
    }

    HybridModel::~HybridModel() = default;
  } // namespace coupling
} // namespace ldemfem
