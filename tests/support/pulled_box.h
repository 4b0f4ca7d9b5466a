// Test support: the far field of the face tests (fe::FarFieldSettings), a
// box pulled along y, its lower face fixed and its upper face driven. 2D:
// 40 L high, the fine band (cells of L) over its top 4 L, coarse cells of
// 8 L at the bottom (the hybrid's lower far field upside down); 3D: 14 L
// high, cells of L in x and z, one module thick, growing by 1.5 in y away
// from the band [5 L, 8 L]. Only for tests.
#ifndef ldemfem_tests_pulled_box_h
#define ldemfem_tests_pulled_box_h

#include <ldemfem/fe/elastic_far_field.h>

namespace ldemfem_test
{
  /// The box, @p n_x modules of @p module_size [m] wide, of FE_Q(@p degree),
  /// granite's E and density with Poisson's ratio @p nu, plane strain, the
  /// faces along x as @p lower and @p upper say.
  inline ldemfem::fe::FarFieldSettings
  pulled_box(const unsigned int          dim,
             const unsigned int          n_x,
             const unsigned int          degree,
             const double                nu,
             const ldemfem::fe::FaceSlip lower,
             const ldemfem::fe::FaceSlip upper,
             const double                module_size = 0.005)
  {
    const double                  L = module_size;
    ldemfem::fe::FarFieldSettings s;
    s.width          = n_x * L;
    s.thickness      = L;
    s.y_bottom       = 0.0;
    s.cell_size      = L;
    s.degree         = degree;
    s.youngs_modulus = 75e9;
    s.poissons_ratio = nu;
    s.density        = 2700;
    s.plane_strain   = true;
    if (dim == 2)
    {
      s.y_top         = 40 * L;
      s.fine_bottom   = 36 * L;
      s.fine_top      = 40 * L;
      s.max_cell_size = 8 * L;
    }
    else
    {
      s.y_top       = 14 * L;
      s.fine_bottom = 5 * L;
      s.fine_top    = 8 * L;
      s.growth      = 1.5;
    }
    s.bottom      = ldemfem::fe::FaceLoad::fixed;
    s.top         = ldemfem::fe::FaceLoad::driven;
    s.bottom_slip = lower;
    s.top_slip    = upper;
    return s;
  }
} // namespace ldemfem_test

#endif
