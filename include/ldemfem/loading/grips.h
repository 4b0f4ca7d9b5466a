#ifndef ldemfem_loading_grips_h
#define ldemfem_loading_grips_h

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <cstdint>
#include <vector>

namespace ldemfem
{
  namespace loading
  {
    /// The lattice nodes each grip holds, in increasing order.
    struct GripNodes
    {
      /// Held by the lower (fixed) grip at y = 0.
      std::vector<std::uint32_t> lower;
      /// Held by the upper (pulled) grip at y = H.
      std::vector<std::uint32_t> upper;
    };

    /**
     * Fixed (clamped) grips on the lower and upper faces (MODEL.md §5): the
     * nodes within @p held_depth [m] of y = 0 are fixed in x, y, z; those
     * within @p held_depth of y = H are fixed in x and z and driven in y
     * (the grip's prescribed displacement). With @p plane_strain, z is fixed
     * at every node.
     */
    GripNodes apply_fixed_grips(const lattice::Lattice            &lattice,
                                const double                       held_depth,
                                const bool                         plane_strain,
                                time_integration::LatticeDynamics &dynamics);
  } // namespace loading
} // namespace ldemfem

#endif
