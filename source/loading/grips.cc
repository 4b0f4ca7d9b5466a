#include <ldemfem/loading/grips.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ldemfem
{
  namespace loading
  {
    using time_integration::DofKind;

    namespace
    {
      /// Frictionless platens (apply_fixed_grips() without lateral
      /// restraint): free x on the held nodes but the middle ones of each
      /// face; platen nodes follow their link's module centre in x.
      void
      free_lateral_motion(const lattice::Lattice            &lattice,
                          const GripNodes                   &grips,
                          time_integration::LatticeDynamics &dynamics)
      {
        // The module centre at the other end of each platen link.
        std::vector<std::uint32_t> partner(lattice.n_nodes(),
                                           lattice::Lattice::invalid_node);
        for (std::size_t b = 0; b < lattice.n_bars(); ++b)
          if (lattice.bar_kind[b] == lattice::BarKind::platen_link)
          {
            const std::uint32_t a = lattice.bar_nodes[2 * b],
                                c = lattice.bar_nodes[2 * b + 1];
            if (lattice.mass[a] > 0.0)
              partner[c] = a;
            else
              partner[a] = c;
          }
        const double xc = 0.5 * lattice.grid().n_x * lattice.grid().module_size;
        const double tol = 1e-9 * lattice.grid().module_size;
        for (const std::vector<std::uint32_t> *face :
             {&grips.lower, &grips.upper})
        {
          double nearest = std::numeric_limits<double>::infinity();
          for (const std::uint32_t n : *face)
            if (lattice.mass[n] > 0.0)
              nearest
                = std::min(nearest,
                           std::abs(lattice.reference_position[3 * n] - xc));
          for (const std::uint32_t n : *face)
            if (lattice.mass[n] == 0.0)
            {
              if (partner[n] != lattice::Lattice::invalid_node)
                dynamics.set_follower(n, 0, partner[n]);
            }
            else if (std::abs(lattice.reference_position[3 * n] - xc)
                     > nearest + tol)
              dynamics.set_dof_kind(n, 0, DofKind::free);
        }
      }
    } // namespace

    GripNodes
    apply_fixed_grips(const lattice::Lattice            &lattice,
                      const double                       held_depth,
                      const bool                         plane_strain,
                      time_integration::LatticeDynamics &dynamics,
                      const bool                         lateral_restraint)
    {
      const double height = lattice.grid().n_y * lattice.grid().module_size;
      const double tol    = held_depth + 1e-9 * lattice.grid().module_size;
      GripNodes    grips;
      grips.lower = lattice::nodes_near_plane(lattice, lattice::y, 0.0, tol);
      grips.upper = lattice::nodes_near_plane(lattice, lattice::y, height, tol);
      if (plane_strain)
        for (std::uint32_t n = 0; n < lattice.n_nodes(); ++n)
          dynamics.set_dof_kind(n, 2, DofKind::fixed);
      for (const std::uint32_t n : grips.lower)
        for (unsigned int d = 0; d < 3; ++d)
          dynamics.set_dof_kind(n, d, DofKind::fixed);
      for (const std::uint32_t n : grips.upper)
      {
        dynamics.set_dof_kind(n, 0, DofKind::fixed);
        dynamics.set_dof_kind(n, 1, DofKind::driven);
        dynamics.set_dof_kind(n, 2, DofKind::fixed);
      }
      if (!lateral_restraint)
        free_lateral_motion(lattice, grips, dynamics);
      return grips;
    }

    GripNodes
    apply_rotating_grips(const lattice::Lattice            &lattice,
                         const double                       held_depth,
                         const bool                         plane_strain,
                         time_integration::LatticeDynamics &dynamics,
                         const bool                         lateral_restraint)
    {
      const GripNodes grips = apply_fixed_grips(
        lattice, held_depth, plane_strain, dynamics, lateral_restraint);
      const double L      = lattice.grid().module_size;
      const double hinge  = 0.5 * lattice.grid().n_x * L;
      const double height = lattice.grid().n_y * L;
      dynamics.add_tilting_platen(
        grips.lower, hinge, 0.0, false, lateral_restraint);
      dynamics.add_tilting_platen(
        grips.upper, hinge, height, true, lateral_restraint);
      return grips;
    }
  } // namespace loading
} // namespace ldemfem
