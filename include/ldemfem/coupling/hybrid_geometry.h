#ifndef ldemfem_coupling_hybrid_geometry_h
#define ldemfem_coupling_hybrid_geometry_h

#include <ldemfem/core/parameters.h>
#include <ldemfem/lattice/lattice.h>

/**
 * @file
 * Where the lattice band and the two far fields of the hybrid model lie
 * (HybridGeometry), and the bridging weight over the overlaps. No deal.II
 * in this header.
 */

namespace ldemfem
{
  namespace coupling
  {
    /**
     * Where the lattice and the two far fields lie in a specimen of
     * `Specimen/Width` W x `Specimen/Height` H x `Specimen/Thickness` T
     * (doc/interface.md, `subsection Coupling`). The lattice is the
     * central band \f$[y_0, y_0 + h]\f$, \f$y_0 = (H - h)/2\f$,
     * h = `Lattice height`; the lower far field is \f$[0, y_0 + w]\f$ and
     * the upper one \f$[y_0 + h - w, H]\f$, w = `Overlap width`; they
     * overlap the lattice on \f$[y_0, y_0 + w]\f$ and
     * \f$[y_0 + h - w, y_0 + h]\f$.
     */
    struct HybridGeometry
    {
      /// W, H, T and the module size L [m].
      double width, height, thickness, module_size;
      /// \f$y_0\f$ [m]: the lattice's node at lattice coordinate y sits at
      /// \f$y + y_0\f$ in the specimen.
      double lattice_bottom;
      /// h [m].
      double lattice_height;
      /// w [m].
      double overlap_width;

      /**
       * From @p prm; throws InputError unless h, w and \f$y_0\f$ are whole
       * multiples of L, \f$L \le w\f$, \f$2 w \le h < H\f$ and
       * \f$y_0 \ge L\f$.
       */
      static HybridGeometry from(const Parameters &prm);

      /// The module grid of the lattice band: W/L x h/L x T/L modules.
      lattice::ModuleGrid lattice_grid() const;

      /**
       * The bridging weight \f$\alpha(y)\f$ [-] at specimen height @p y [m]:
       * 0 below \f$y_0\f$, \f$(y - y_0)/w\f$ across the lower overlap, 1 in
       * the lattice-only band, \f$(y_0 + h - y)/w\f$ across the upper overlap,
       * 0 above. No floor here.
       */
      double alpha(const double y) const;

      /// Whether specimen height @p y [m] lies in a (closed) overlap.
      bool in_overlap(const double y) const;
    };
  } // namespace coupling
} // namespace ldemfem

#endif
