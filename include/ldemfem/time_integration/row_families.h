#ifndef ldemfem_time_integration_row_families_h
#define ldemfem_time_integration_row_families_h

#include <ldemfem/time_integration/structured_rows.h>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * The 15 bar families of a row of modules of StructuredRows: the node
     * sets of a row and of the next one, and for each family the sets its
     * bars join. Shared by StructuredRows::build() (structured_rows.cc),
     * which checks the lattice's bar list against them, and the row kernel
     * (structured_row_kernel.cc).
     *
     * In an unnamed namespace, as they were in the kernel's file: with
     * internal linkage the compiler makes the same machine code of the row
     * kernel as before the split (checked with objdump); in a named
     * namespace it allocates the kernel's stack slots differently.
     */
    namespace
    {
      /// The node sets of a row: corners at z = 0 and z = L and centres of
      /// the row, and the same of the next row.
      enum Set : unsigned int
      {
        c0,
        c1,
        centre,
        c0_up,
        c1_up,
        centre_up,
        n_sets
      };

      /// A family: its bars go from set a at column i to set b at column
      /// i + shift; diagonal or longitudinal.
      struct Family
      {
        unsigned int a, b, shift;
        bool         diagonal;
      };

      // In the order of the slots of a row.
      constexpr Family families[StructuredRows::n_families]
        = {{c0, c1, 0, false},            // 0: z edge
           {c0, centre, 0, true},         // 1: corner to its module's centre
           {c0, c0, 1, false},            // 2: x edge
           {c0, c0_up, 0, false},         // 3: y edge
           {c1, centre, 0, true},         // 4
           {c1, c1, 1, false},            // 5
           {c1, c1_up, 0, false},         // 6
           {centre, c0, 1, true},         // 7: centre to the corners at i + 1
           {centre, c1, 1, true},         // 8
           {centre, centre, 1, false},    // 9: x centre link
           {centre, c0_up, 0, true},      // 10: centre to the corners above
           {centre, c1_up, 0, true},      // 11
           {centre, centre_up, 0, false}, // 12: y centre link
           {centre, c0_up, 1, true},      // 13
           {centre, c1_up, 1, true}};     // 14

      /// Whether family @p f has bars ending in the next row.
      constexpr bool
      reaches_up(const unsigned int f)
      {
        return families[f].b >= c0_up;
      }
    } // namespace
  }   // namespace time_integration
} // namespace ldemfem

#endif
