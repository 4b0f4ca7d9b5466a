#include <ldemfem/loading/grips.h>

namespace ldemfem
{
  namespace loading
  {
    using time_integration::DofKind;

    GripNodes
    apply_fixed_grips(const lattice::Lattice            &lattice,
                      const double                       held_depth,
                      const bool                         plane_strain,
                      time_integration::LatticeDynamics &dynamics)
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
      return grips;
    }
  } // namespace loading
} // namespace ldemfem
