#ifndef ldemfem_lattice_specimen_shape_h
#define ldemfem_lattice_specimen_shape_h

#include <ldemfem/lattice/lattice.h>

#include <vector>

namespace ldemfem
{
  namespace lattice
  {
    /**
     * The modules of a dog-bone specimen (van Vliet's shape, paper Fig. 3):
     * the block of @p grid (width \f$W = n_x L\f$, height \f$H = n_y L\f$)
     * with a circular notch of radius @p notch_radius \f$r\f$ [m] cut into
     * each lateral face at mid-height, leaving a neck of width
     * @p neck_width \f$w_n\f$ [m]. The notch centres are at
     * \f$(-(r - d), H/2)\f$ and \f$(W + r - d, H/2)\f$ with
     * \f$d = (W - w_n)/2\f$ the notch depth; a module exists when its centre
     * lies outside both circles. For van Vliet's series \f$w_n = 0.6 D\f$,
     * \f$r = 0.725 D\f$, \f$H = 1.5 D\f$ with \f$D = W\f$: the notches then
     * span \f$0.25 D \le y \le 1.25 D\f$.
     *
     * Returns the mask for Lattice's constructor (index
     * \f$i + n_x (j + n_y k)\f$). Throws std::invalid_argument unless
     * \f$0 < w_n < W\f$, \f$r \ge d\f$ and the notch stays inside the height.
     */
    std::vector<bool> dogbone_modules(const ModuleGrid &grid,
                                      const double      neck_width,
                                      const double      notch_radius);
  } // namespace lattice
} // namespace ldemfem

#endif
