#ifndef ldemfem_time_integration_structured_rows_h
#define ldemfem_time_integration_structured_rows_h

#include <ldemfem/lattice/lattice.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * The tension of a bar past its elastic limit, for
     * StructuredRows::row_forces() (the slow path: called only for the
     * undamaged bars whose elongation exceeds their stored limit, i.e. at
     * their first damage; the damaged ones are done in the vector loops).
     */
    class PastLimitLaw
    {
    public:
      /// The tension [N] of bar @p bar (its id in the lattice), whose state
      /// is at @p slot of the slot-ordered arrays, at elongation
      /// @p elongation [m]; updates the bar's history.
      virtual double tension(const std::size_t bar,
                             const std::size_t slot,
                             const double      elongation)
        = 0;

    protected:
      ~PastLimitLaw() = default;
    };

    /**
     * The full \f$n_x \times n_y \times 1\f$ module lattice of
     * lattice::Lattice seen as rows of modules, for a step written for the
     * vector units (doc/performance.md, "The structured step").
     *
     * Row j (0 <= j < n_y) is the nodes \f$[jR, (j+1)R)\f$, \f$R = 3 n_x +
     * 2\f$: per column i the corners at z = 0 and z = L and the centre of
     * module (i, j); row n_y is the \f$2(n_x+1)\f$ corners of the top face. The
     * bars whose smaller node lies in row j are those of the lattice's bar list
     * \f$[B_j, B_{j+1})\f$; they form 15 families (4 of the z = 0 corners,
     * 3 of the z = L corners, 8 of the centres), each a run of consecutive
     * columns (family(), family_length()). Bar-indexed state (secant factor,
     * elastic limit, stiffness) is kept in *slot* order: within the range
     * of row j, family f, column i is slot \f$B_j + o_f + i\f$ with the
     * offsets \f$o_f\f$ of the row's type, so every family is a unit-stride
     * run. slot() and bar() convert between the two orders.
     *
     * row_forces() adds the forces of the bars of one row to the nodes in
     * exactly the order of a serial loop over the bar list (per node: the
     * bars from smaller nodes in increasing node order, then its own bars in
     * increasing partner order), with the same floating-point operations
     * per bar as LatticeDynamics's bar-list path, so both give the same
     * bits.
     *
     * No deal.II; build() verifies the whole bar list against this pattern.
     */
    class StructuredRows
    {
    public:
      /// Number of bar families of a row.
      static constexpr unsigned int n_families = 15;
      /// Columns per segment of the row kernel.
      static constexpr unsigned int kernel_segment = 64;

      /**
       * The rows of @p lattice, or null if it is not a full
       * \f$n_x \times n_y \times 1\f$ grid whose module bars follow the
       * pattern above (a masked lattice, \f$n_z > 1\f$, rest lengths other
       * than \f$L\f$ and \f$\frac{\sqrt3}{2}L\f$). Platen links (after the
       * module bars) are allowed: they are not part of any row.
       */
      static std::unique_ptr<StructuredRows>
      build(const lattice::Lattice &lattice);

      /// Rows: \f$n_y + 1\f$.
      std::size_t
      n_rows() const
      {
        return std::size_t(ny) + 1;
      }

      /// Nodes per row of modules, \f$R = 3 n_x + 2\f$ (the top row has
      /// \f$2 (n_x + 1)\f$).
      std::size_t
      row_nodes() const
      {
        return 3 * std::size_t(nx) + 2;
      }

      /// First bar (and first slot) of row @p row; row_first_bar(n_rows())
      /// is the number of module bars.
      std::size_t
      row_first_bar(const std::size_t row) const
      {
        return first_bar[row];
      }

      /// The slot of bar @p bar of row @p row.
      std::size_t
      slot(const std::size_t row, const std::size_t bar) const
      {
        const std::size_t b0 = first_bar[row];
        return b0 + slot_of_bar[row_type(row)][bar - b0];
      }

      /// The bar at slot @p slot of row @p row.
      std::size_t
      bar(const std::size_t row, const std::size_t slot) const
      {
        const std::size_t b0 = first_bar[row];
        return b0 + bar_of_slot[row_type(row)][slot - b0];
      }

      /// The arrays row_forces() works on for one row.
      struct Row
      {
        /// Positions of all nodes, 3 per node [m].
        const double *x;
        /// Forces of the nodes of the row (3 per node, the row's first node
        /// first), to which the row's bars are added; null: only the forces
        /// on the next row are wanted.
        double *f_row;
        /// Forces of the nodes of the next row (the same layout), or null:
        /// those are not wanted (another rank computes them).
        double *f_up;
        /// Per bar of the row in slot order, from the row's first slot:
        /// \f$k s\f$ [N/m] (stiffness times secant factor), the stiffness
        /// k [N/m] (read only for damaged bars in compression or past their
        /// limit), and the elastic limit m [m], negative once the bar is
        /// damaged. A damaged bar stretched past its limit gets its new
        /// \f$k s\f$ and m here (see row_forces()).
        double       *factor;
        const double *stiffness;
        float        *limit;
        /// Per bar of the lattice, in bar order (indexed by bar id): the
        /// history \f$\kappa\f$ (updated for the damaged bars stretched
        /// past their limit), \f$\varepsilon_p\f$ and
        /// \f$\varepsilon_r\f$ (constitutive::secant_factor()).
        double       *kappa;
        const double *eps_p, *eps_r;
        /**
         * With @p keep_up, f_up holds zeros and the call after this one on
         * the same thread is row + 1's of the same step, with the same
         * @p owner and @p generation (a number that changes every step):
         * the next row's positions and partial forces then stay in the
         * kernel's buffers for that call, and f_up is left as it is (zero)
         * until that call writes the row's forces.
         */
        bool          keep_up;
        const void   *owner;
        std::uint64_t generation;
        /// Every node is at its layer's z (layer_z()): each family's bars
        /// then have one dz, which the kernel need not read.
        bool plane_strain;
        /**
         * Null, or (with f_row) where the row's elastic energy goes [J]:
         * \f$\sum_b \frac12 t_b e_b\f$ over the row's bars in bar order,
         * from 0, with \f$t_b\f$ BarStates::current_tension() at the
         * positions and the state after this call: the chunk's elastic
         * term of LatticeDynamics::energies(), bit for bit.
         */
        double *elastic_energy = nullptr;
      };

      /**
       * Add the forces of the bars of row @p row to @p arrays.f_row and
       * @p arrays.f_up: \f$l = |d|\f$, \f$e = l - l_0\f$,
       * \f$t = (k s)\,e\f$, or \f$k e\f$ if damaged (\f$m < 0\f$) and in
       * compression (\f$e \le 0\f$), force \f$(t/l)\,d\f$ on the smaller
       * node and its opposite on the other.
       *
       * A bar with \f$e > |m|\f$ is past its limit. If it is already
       * damaged (\f$\kappa > \varepsilon_p\f$: softening, or broken) the
       * family's vector loop applies the bilinear law itself, branch-free:
       * \f$\kappa \leftarrow \max(\kappa, e / l_0)\f$, the secant
       * \f$s = \varepsilon_p (\varepsilon_r - \kappa) / (\kappa
       * (\varepsilon_r - \varepsilon_p))\f$ (0 once \f$\kappa \ge
       * \varepsilon_r\f$), \f$t = (k s) e\f$, and the stored \f$k s\f$ and
       * \f$m = -\lfloor \kappa l_0 \rfloor\f$ (rounded down as
       * BarStates stores it): the same operations as
       * constitutive::secant_factor() and BarStates::law_tension(),
       * so the same bits. Only an undamaged bar past its limit (its first
       * damage) takes its tension from @p law.
       *
       * Returns the number of bars that broke (\f$\kappa\f$ reached
       * \f$\varepsilon_r\f$) in the vector loops; those @p law saw are
       * counted by it.
       */
      std::size_t
      row_forces(const std::size_t row, const Row &arrays, PastLimitLaw &law);

      /// The reference z of the corners at z = 0 and z = L and of the
      /// centres [m] (every node of the lattice lies at its layer's).
      const std::array<double, 3> &
      layer_z() const
      {
        return layer_zs;
      }

      /// Bytes held by the tables of this object.
      std::size_t memory_consumption() const;

      /// The instruction set row_forces() was compiled for at run time.
      static const char *vector_instruction_set();

    private:
      StructuredRows() = default;

      /// 0: a row of modules with another row of modules above, 1: the
      /// last row of modules, 2: the top row of corners.
      unsigned int
      row_type(const std::size_t row) const
      {
        return row + 1 < ny ? 0 : row + 1 == ny ? 1 : 2;
      }

      unsigned int nx = 0, ny = 0;
      /// \f$l_0\f$ of edges and centre links, and of diagonals [m].
      double edge_length = 0, diagonal_length = 0;
      /// See layer_z().
      std::array<double, 3> layer_zs{};
      /// First bar of every row, and the number of module bars.
      std::vector<std::size_t> first_bar;
      /// Per row type: the length of every family, and the first slot (from
      /// the row's first) of every family in every segment of columns of
      /// the row kernel (segment-major: a segment's bars are consecutive).
      std::array<std::array<unsigned int, n_families>, 3> length;
      std::array<std::vector<unsigned int>, 3>            offset;
      /// Per row type: slot of each bar of a row (both relative to the
      /// row's first bar), and its inverse.
      std::array<std::vector<std::uint32_t>, 3> slot_of_bar, bar_of_slot;
      /// Segments of columns of the row kernel, times the families: the
      /// hints of one row.
      std::size_t
      hints_per_row() const
      {
        return (std::size_t(nx) + 1 + kernel_segment - 1) / kernel_segment
               * n_families;
      }
      /**
       * Per row, segment and family: whether the family had bars past their
       * elastic limit when row_forces() last computed it. Such a family
       * takes the pass with the law at once instead of the fast pass first
       * (a crack opening or a damaged bar stretched on stays past its
       * limit from step to step). Only a choice of passes, which give the
       * same forces: a stale hint changes no result. A row is computed by
       * one thread at a time, so each hint has one writer.
       */
      std::vector<unsigned char> law_hints;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
