/**
 * @file
 * The row kernel of StructuredRows (row_forces()), per instruction set.
 * Built with `-fno-math-errno -ffp-contract=off -fno-trapping-math`
 * (CMakeLists.txt).
 */

#include <ldemfem/time_integration/instruction_sets.h>
#include <ldemfem/time_integration/row_families.h>
#include <ldemfem/time_integration/structured_rows.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <type_traits>

// How a row is computed (row_forces()): the row is cut into segments of
// `segment` columns. For each segment the positions of the row and of the
// next row are transposed into one array per node set and coordinate (the
// lattice keeps them x, y, z per node); each of the 15 bar families is then
// one unit-stride loop over the segment's columns (the same operations per
// bar as LatticeDynamics's bar-list fast path, vectorised; in plane strain
// with the family's one dz), writing its forces into a buffer whose entry
// before the first is the segment's column before the first (carried over from
// the previous segment). The forces of the nodes, in per-set arrays, then get
// each node's contributions in the bar list's order by unit-stride loops, and
// the row's are transposed back (every array starts on a cache line, so the
// loops load and store whole lines). The next row's positions and partial
// forces stay in RowBuffers for the next call when the caller says so
// (Row::keep_up), so that a row is transposed in and out once per step.
//
// Where a family has no bar at a column (the last column, the top row) its
// buffer holds a zero of the sign that leaves the sum unchanged: -0 where
// the buffer is added (x + -0 = x for every x, also x = +0 and -0), +0 where
// it is subtracted (x - +0 = x). A missing bar's entry is only ever added
// if its smaller node exists and only subtracted otherwise, so the sums are
// bit for bit those of the bar list, which leaves such bars out.

namespace ldemfem
{
  namespace time_integration
  {
    namespace
    {
      /// Columns per segment.
      constexpr unsigned int segment = StructuredRows::kernel_segment;
      /// Entries per array of a segment's positions (its segment + 1
      /// columns, rounded up to whole cache lines) and the index of column
      /// i0 in a family's force buffer (whose entry before it is the column
      /// before the segment): every array starts on a cache line, and the
      /// family loops store to whole lines.
      constexpr unsigned int span_entries = segment + 8, first_column = 8;

      /// What the kernel needs to know of a row.
      struct RowShape
      {
        const StructuredRows *rows;
        std::size_t           row;
        unsigned int          nx, ny;
        double                edge_length, diagonal_length;
        /// z of the corners at z = 0, at z = L and of the centres [m].
        const double       *layer_z;
        const unsigned int *length, *offset;
        /// The bar of every slot of the row, from the row's first
        /// (StructuredRows::bar()), and the row's first bar.
        const std::uint32_t *bar_of_slot;
        /// The inverse: the slot of every bar of the row, from the row's
        /// first (StructuredRows::slot()).
        const std::uint32_t *slot_of_bar;
        std::size_t          first_bar;
        /// Per segment and family of the row: whether it had bars past
        /// their limit in the last step (StructuredRows::law_hints).
        unsigned char *law_hints;
        /// Bars of the row.
        std::size_t n_bars;
      };

      /// Whether a bar at elongation @p e with limit @p m (negative once
      /// damaged) needs the law: past its elastic limit.
      inline __attribute__((always_inline)) bool
      needs_law(const double e, const float m)
      {
        return e > static_cast<double>(std::fabs(m));
      }

      /// A bar's vector from a to b and its length [m].
      struct BarVector
      {
        double dx, dy, dz, l;
      };

      /// The vector of bar q of a family (in plane strain with the family's
      /// one dz, which is then also what the positions give).
      template <bool plane_strain>
      inline __attribute__((always_inline)) BarVector
      bar_vector(const unsigned int q,
                 const double *__restrict xa,
                 const double *__restrict ya,
                 const double *__restrict za,
                 const double *__restrict xb,
                 const double *__restrict yb,
                 const double *__restrict zb,
                 const double dz_family)
      {
        const double dx = xb[q] - xa[q], dy = yb[q] - ya[q],
                     dz = plane_strain ? dz_family : zb[q] - za[q];
        return {dx, dy, dz, std::sqrt(dx * dx + dy * dy + dz * dz)};
      }

      /// What family_loop() found: bars that need the law, damaged bars in
      /// compression.
      enum Found : int
      {
        law_bars        = 1,
        compressed_bars = 2
      };

      /**
       * The fast path of n bars of one family: the tension (k s) e, or with
       * @p damaged_compression k e where a damaged bar (m < 0) is in
       * compression; returns the Found bits. The first pass runs without k
       * (an undamaged lattice never reads it), and again with k over the
       * families where it found damaged bars in compression.
       */
      template <bool damaged_compression, bool plane_strain>
      inline __attribute__((always_inline)) int
      family_loop(const unsigned int n,
                  const double *__restrict xa,
                  const double *__restrict ya,
                  const double *__restrict za,
                  const double *__restrict xb,
                  const double *__restrict yb,
                  const double *__restrict zb,
                  const double l0,
                  const double dz_family,
                  const double *__restrict factor,
                  const double *__restrict k,
                  const float *__restrict lim,
                  double *__restrict tx,
                  double *__restrict ty,
                  double *__restrict tz)
      {
        int law = 0, compressed = 0;
        for (unsigned int q = 0; q < n; ++q)
        {
          const auto [dx, dy, dz, l]
            = bar_vector<plane_strain>(q, xa, ya, za, xb, yb, zb, dz_family);
          const double e = l - l0;
          const float  m = lim[q];
          const int    c = (m < 0.0f) & (e <= 0.0);
          double       f = factor[q];
          if constexpr (damaged_compression)
            f = c ? k[q] : f;
          const double g = f * e / l;
          tx[q]          = g * dx;
          ty[q]          = g * dy;
          tz[q]          = g * dz;
          law |= needs_law(e, m);
          compressed |= c;
        }
        return (law ? law_bars : 0) | (compressed ? compressed_bars : 0);
      }

      /// The largest float not above x >= 0, of the double just below x
      /// if x > 0: what LatticeDynamics stores as the elastic limit
      /// (float_not_above(nextafter(x, 0))), by integer steps on the bits
      /// so that it vectorises.
      inline __attribute__((always_inline)) float
      limit_below(const double x)
      {
        std::uint64_t xb;
        std::memcpy(&xb, &x, sizeof(xb));
        xb -= x > 0.0;
        double y;
        std::memcpy(&y, &xb, sizeof(y));
        float         f = static_cast<float>(y);
        std::uint32_t fb;
        std::memcpy(&fb, &f, sizeof(fb));
        fb -= static_cast<double>(f) > y;
        std::memcpy(&f, &fb, sizeof(f));
        return f;
      }

      /// What family_law_loop() found: bars that broke, whether any bar was
      /// past its limit, whether any was left for the law.
      struct LawPass
      {
        unsigned int broke;
        bool         past_limit, for_law;
      };

      /**
       * The pass of family_loop() over a family with bars past their limit
       * (\f$e > |m|\f$): the tension of every bar as family_loop() with
       * damaged_compression, except the damaged bars (\f$\kappa >
       * \varepsilon_p\f$) past their limit, which get the bilinear law
       * here, masked: \f$\kappa' = \max(\kappa, e/l_0)\f$, \f$s = 0\f$
       * if \f$\kappa' \ge \varepsilon_r\f$ else
       * \f$\varepsilon_p(\varepsilon_r - \kappa') / (\kappa'
       * (\varepsilon_r - \varepsilon_p))\f$, \f$t = (k s) e\f$; their new
       * \f$k s\f$, limit \f$-\lfloor \kappa' l_0\rfloor\f$ and
       * \f$\kappa'\f$ (into @p kappa_new, \f$\kappa\f$ for the others)
       * are stored. These are the operations of
       * constitutive::secant_factor() and BarStates::law_tension() and
       * BarStates::store() for such a bar, in the same order. @p kappa,
       * @p eps_p and @p eps_r are read at the family's bar ids @p bars.
       * Returns the number of bars that broke here, and whether any bar was
       * past its limit and any was left for the law (an undamaged bar past
       * its limit: law_flags() finds them). Writing no per-bar flag here
       * keeps every array of the loop 8 bytes or 4 wide, so that it
       * vectorises at the full width.
       */
      template <bool plane_strain>
      inline __attribute__((always_inline)) LawPass
      family_law_loop(const unsigned int n,
                      const double *__restrict xa,
                      const double *__restrict ya,
                      const double *__restrict za,
                      const double *__restrict xb,
                      const double *__restrict yb,
                      const double *__restrict zb,
                      const double l0,
                      const double dz_family,
                      double *__restrict factor,
                      const double *__restrict k,
                      float *__restrict lim,
                      const std::uint32_t *__restrict bars,
                      const double *__restrict kappa,
                      const double *__restrict eps_p,
                      const double *__restrict eps_r,
                      double *__restrict kappa_new,
                      double *__restrict tx,
                      double *__restrict ty,
                      double *__restrict tz)
      {
        unsigned int broke    = 0;
        int          any_past = 0, any_for_law = 0;
        for (unsigned int q = 0; q < n; ++q)
        {
          const auto [dx, dy, dz, l]
            = bar_vector<plane_strain>(q, xa, ya, za, xb, yb, zb, dz_family);
          const double        e    = l - l0;
          const float         m    = lim[q];
          const std::uint32_t b    = bars[q];
          const double        kap  = kappa[b];
          const double        ep   = eps_p[b];
          const double        er   = eps_r[b];
          const bool          need = needs_law(e, m);
          const bool          soft = need & (kap > ep);
          // The law (secant_factor() with strain e / l0).
          const double strain = e / l0;
          const double kn     = strain > kap ? strain : kap;
          // Computed for every bar, then selected: a division under a
          // condition would keep the loop from vectorising.
          const double secant = ep * (er - kn) / (kn * (er - ep));
          const double s      = kn >= er ? 0.0 : secant;
          const double ks     = k[q] * s;
          const float  mn     = -limit_below(kn * l0);
          // The fast path (damaged compression included).
          const bool   c   = (m < 0.0f) & (e <= 0.0);
          const double old = factor[q];
          const double f   = soft ? ks : (c ? k[q] : old);
          const double g   = f * e / l;
          tx[q]            = g * dx;
          ty[q]            = g * dy;
          tz[q]            = g * dz;
          factor[q]        = soft ? ks : old;
          lim[q]           = soft ? mn : m;
          kappa_new[q]     = soft ? kn : kap;
          broke += soft & (kn >= er) & (kap < er);
          any_past |= need;
          any_for_law |= need & !soft;
        }
        return {broke, any_past != 0, any_for_law != 0};
      }

      /// Flag (@p past) the bars of a family that family_law_loop() left
      /// for the law: past their limit (\f$e > |m|\f$) and undamaged
      /// (\f$\kappa \le \varepsilon_p\f$; the damaged ones have their new
      /// kappa, above eps_p, by then).
      inline __attribute__((always_inline)) void
      law_flags(const unsigned int n,
                const double *__restrict xa,
                const double *__restrict ya,
                const double *__restrict za,
                const double *__restrict xb,
                const double *__restrict yb,
                const double *__restrict zb,
                const double l0,
                const float *__restrict lim,
                const std::uint32_t *__restrict bars,
                const double *__restrict kappa,
                const double *__restrict eps_p,
                unsigned char *__restrict past)
      {
        for (unsigned int q = 0; q < n; ++q)
          past[q]
            = needs_law(bar_vector<false>(q, xa, ya, za, xb, yb, zb, 0.0).l
                          - l0,
                        lim[q])
              & !(kappa[bars[q]] > eps_p[bars[q]]);
      }

      /**
       * Prefetch the bar state of @p n slots from @p p, prefetch_distance
       * slots on: about a segment ahead, since slots are segment-major. Each
       * family reads a run of only 64 slots, too short for the hardware
       * prefetchers to follow (without this the rows ran 13-17 % slower on
       * 400x400x1 and 700x700x1, doc/performance.md). The addresses are
       * only hints (they may lie past the array; a prefetch never faults).
       */
      template <typename T>
      inline __attribute__((always_inline)) void
      prefetch_ahead(const T *p, const unsigned int n)
      {
        constexpr std::size_t prefetch_distance = 1024;
        const std::uintptr_t  first
          = reinterpret_cast<std::uintptr_t>(p) + prefetch_distance * sizeof(T);
        for (std::uintptr_t q = 0; q < n * sizeof(T); q += 64)
          __builtin_prefetch(reinterpret_cast<const void *>(first + q), 0, 2);
      }

      /// Prefetch the cache lines of @p p over the entries [first, end), for
      /// reading (@p write 0) or writing (1); only hints.
      template <typename T>
      inline __attribute__((always_inline)) void
      prefetch_range(const T          *p,
                     const std::size_t first,
                     const std::size_t end,
                     const int         write)
      {
        const std::uintptr_t e = reinterpret_cast<std::uintptr_t>(p + end);
        for (std::uintptr_t q = reinterpret_cast<std::uintptr_t>(p + first)
                                & ~std::uintptr_t(63);
             q < e;
             q += 64)
          if (write)
            __builtin_prefetch(reinterpret_cast<const void *>(q), 1, 2);
          else
            __builtin_prefetch(reinterpret_cast<const void *>(q), 0, 2);
      }

      /// The work arrays of one segment.
      struct Workspace
      {
        /// Forces per family and coordinate; entry first_column + q is
        /// column i0 + q.
        alignas(
          64) double t[StructuredRows::n_families][3][first_column + segment];
        /// Flags of one family's bars for the law (8 spare: read by eight).
        alignas(64) unsigned char past[segment + 8];
        /// kappa of one family's bars after family_law_loop().
        alignas(64) double kappa_new[segment];
      };

      /**
       * The positions and forces of a row and of the next one, per segment,
       * set and coordinate, in two halves (this row's and the next row's)
       * that swap roles from one row to the next: with Row::keep_up the
       * next row's positions and partial forces stay here for the next call
       * (that row's, by the same thread, in the same step) instead of being
       * copied back and forth through the lattice's arrays.
       */
      struct RowBuffers
      {
        std::vector<double> p[2], f[2];

        /// Size both halves for @p n_segments segments (plus a cache line,
        /// to start them on one).
        void
        reserve(const std::size_t n_segments)
        {
          for (unsigned int h = 0; h < 2; ++h)
          {
            p[h].resize(n_segments * 9 * span_entries + 8);
            f[h].resize(n_segments * 9 * segment + 8);
          }
        }

        /// The first cache line of @p v.
        static double *
        aligned(std::vector<double> &v)
        {
          const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(v.data());
          return reinterpret_cast<double *>((a + 63) & ~std::uintptr_t(63));
        }
        /// What the half `half` holds: row `row` of `owner`'s step
        /// `generation` (owner null: nothing).
        const void   *owner      = nullptr;
        std::size_t   row        = 0;
        std::uint64_t generation = 0;
        unsigned int  half       = 0;

        /// Positions of the three sets of half h, segment g.
        double (*positions(const unsigned int h,
                           const std::size_t  g))[3][span_entries]
        {
          return reinterpret_cast<double(*)[3][span_entries]>(
            aligned(p[h]) + g * 9 * span_entries);
        }

        /// Forces of the three sets of half h, segment g.
        double (*forces(const unsigned int h, const std::size_t g))[3][segment]
        {
          return reinterpret_cast<double(*)[3][segment]>(aligned(f[h])
                                                         + g * 9 * segment);
        }
      };

      thread_local RowBuffers row_buffers;

      /// The elastic energy of each bar of the row being computed, in slot
      /// order (Row::elastic_energy).
      thread_local std::vector<double> row_energy_terms;

      /**
       * The elastic energies \f$\frac12 t e\f$ of n bars of one family,
       * into @p terms (at their slots), with
       * t from the state the step has just stored (@p factor, @p k,
       * @p lim): \f$(k s) e\f$, or \f$k e\f$ if damaged (m < 0) and in
       * compression. That is BarStates::current_tension() bit for bit:
       * within the limit its fast path; past it (a bar the law has just
       * stretched, whose limit is \f$\kappa l_0\f$ rounded down) the law at
       * the stored kappa, which gives the stored \f$k s\f$ again.
       */
      template <bool plane_strain>
      inline __attribute__((always_inline)) void
      family_energies(const unsigned int n,
                      const double *__restrict xa,
                      const double *__restrict ya,
                      const double *__restrict za,
                      const double *__restrict xb,
                      const double *__restrict yb,
                      const double *__restrict zb,
                      const double l0,
                      const double dz_family,
                      const double *__restrict factor,
                      const double *__restrict k,
                      const float *__restrict lim,
                      double *__restrict terms)
      {
        for (unsigned int q = 0; q < n; ++q)
        {
          const double e
            = bar_vector<plane_strain>(q, xa, ya, za, xb, yb, zb, dz_family).l
              - l0;
          const float  m = lim[q];
          const double t = (e > 0.0) | (m >= 0.0f) ? factor[q] * e : k[q] * e;
          terms[q]       = 0.5 * t * e;
        }
      }

      /// v -= a[q] for each array a of @p minus in turn, then v += b[q] for
      /// each b of @p plus, over n entries of @p v.
      template <std::size_t M, std::size_t P>
      inline __attribute__((always_inline)) void
      add_in_order(const unsigned int n,
                   double *__restrict v,
                   const std::array<const double *, M> &minus,
                   const std::array<const double *, P> &plus)
      {
        for (unsigned int q = 0; q < n; ++q)
        {
          double s = v[q];
          for (std::size_t m = 0; m < M; ++m)
            s -= minus[m][q];
          for (std::size_t p = 0; p < P; ++p)
            s += plus[p][q];
          v[q] = s;
        }
      }

      /// The most nodes split_nodes() and join_nodes() take: 3 per column
      /// (2 in the top row) of a segment and the column after it, rounded
      /// up so that each coordinate's array starts on a cache line.
      constexpr unsigned int max_nodes = 3 * span_entries;

      /**
       * The coordinates of @p m consecutive nodes (3 per node in @p p) as
       * one array per node set and coordinate: node @p S q + t goes to
       * sets[t][d][q] (@p S nodes per column; N entries per array). Two
       * passes that the compiler vectorises (groups of 3 and of S).
       */
      template <unsigned int S, unsigned int N>
      inline __attribute__((always_inline)) void
      split_nodes(const unsigned int m,
                  const double *__restrict p,
                  double (*__restrict sets)[3][N])
      {
        alignas(64) double c[3][max_nodes];
        for (unsigned int k = 0; k < m; ++k)
        {
          c[0][k] = p[3 * k];
          c[1][k] = p[3 * k + 1];
          c[2][k] = p[3 * k + 2];
        }
        const unsigned int full = m / S;
        for (unsigned int d = 0; d < 3; ++d)
        {
          for (unsigned int q = 0; q < full; ++q)
            for (unsigned int t = 0; t < S; ++t)
              sets[t][d][q] = c[d][S * q + t];
          for (unsigned int t = 0; t < m - S * full; ++t)
            sets[t][d][full] = c[d][S * full + t];
        }
      }

      /// The inverse of split_nodes() for the force arrays (segment
      /// columns).
      template <unsigned int S>
      inline __attribute__((always_inline)) void
      join_nodes(const unsigned int m,
                 const double (*__restrict sets)[3][segment],
                 double *__restrict p)
      {
        alignas(64) double c[3][max_nodes];
        const unsigned int full = m / S;
        for (unsigned int d = 0; d < 3; ++d)
        {
          for (unsigned int q = 0; q < full; ++q)
            for (unsigned int t = 0; t < S; ++t)
              c[d][S * q + t] = sets[t][d][q];
          for (unsigned int t = 0; t < m - S * full; ++t)
            c[d][S * full + t] = sets[t][d][full];
        }
        for (unsigned int k = 0; k < m; ++k)
        {
          p[3 * k]     = c[0][k];
          p[3 * k + 1] = c[1][k];
          p[3 * k + 2] = c[2][k];
        }
      }

      inline __attribute__((always_inline)) std::size_t
      row_forces_body(const RowShape            &shape,
                      const StructuredRows::Row &a,
                      PastLimitLaw              &law)
      {
        std::size_t        broke = 0;
        const std::size_t  row   = shape.row;
        const unsigned int nx = shape.nx, ny = shape.ny, W = nx + 1;
        const std::size_t  R        = 3 * std::size_t(nx) + 2;
        const bool         a_side   = a.f_row != nullptr;
        const bool         up       = a.f_up != nullptr && row < ny;
        const bool         centres  = row < ny;
        const bool         centres1 = row + 1 < ny;
        const double      *x        = a.x + 3 * row * R;

        Workspace w;
        for (unsigned int f = 0; f < StructuredRows::n_families; ++f)
          for (unsigned int d = 0; d < 3; ++d)
            w.t[f][d][first_column - 1] = 0.0;

        // This row's positions and forces from the last call (see
        // RowBuffers), or from the lattice's arrays.
        // The row's elastic energy (Row::elastic_energy): each bar's term
        // at its slot, summed in bar order at the end.
        const bool energies = a.elastic_energy != nullptr && a_side;
        if (energies)
          row_energy_terms.resize(shape.n_bars);
        RowBuffers       &buffers    = row_buffers;
        const std::size_t n_segments = (W + segment - 1) / segment;
        buffers.reserve(n_segments);
        const bool carried = a_side && buffers.owner == a.owner
                             && buffers.row == row
                             && buffers.generation == a.generation;
        const unsigned int h_row = carried ? buffers.half : 0, h_up = 1 - h_row;
        const bool         keep = up && a.keep_up;

        // Columns of set s that exist.
        const auto columns = [&](const unsigned int s) -> unsigned int
        {
          if (s == centre)
            return centres ? nx : 0;
          if (s == centre_up)
            return centres1 ? nx : 0;
          if (s >= c0_up)
            return row < ny ? W : 0;
          return W;
        };

        // Nodes per column of row r (2 in the top row), and split_nodes() /
        // join_nodes() with that many.
        const auto stride = [&](const std::size_t r) -> unsigned int
        { return r == ny ? 2 : 3; };
        const auto split = [&](const std::size_t  r,
                               const unsigned int m,
                               const double      *p,
                               auto               sets)
        {
          if (stride(r) == 2)
            split_nodes<2>(m, p, sets);
          else
            split_nodes<3>(m, p, sets);
        };
        const auto join = [&](const std::size_t  r,
                              const unsigned int m,
                              const double(*sets)[3][segment],
                              double *p)
        {
          if (stride(r) == 2)
            join_nodes<2>(m, sets, p);
          else
            join_nodes<3>(m, sets, p);
        };

        // The bar state that the law passes of segment g will read: kappa,
        // eps_p and eps_r in bar order (about the segment's slot range: a
        // segment's bars are also about consecutive in bar order) and the
        // stiffness, if any family of the segment had bars past their limit.
        // Read by gathers and only there, so the hardware prefetchers do not
        // see them coming.
        const auto prefetch_law_state = [&](const std::size_t g)
        {
          if (g >= n_segments)
            return;
          const unsigned char *h
            = shape.law_hints + g * StructuredRows::n_families;
          std::uint64_t hints[2] = {0, 0};
          std::memcpy(hints, h, StructuredRows::n_families);
          if ((hints[0] | hints[1]) == 0)
            return;
          const std::size_t first
            = shape.offset[g * StructuredRows::n_families];
          const std::size_t end
            = g + 1 < n_segments
                ? shape.offset[(g + 1) * StructuredRows::n_families]
                : shape.n_bars;
          prefetch_range(a.kappa + shape.first_bar, first, end, 1);
          prefetch_range(a.eps_p + shape.first_bar, first, end, 0);
          prefetch_range(a.eps_r + shape.first_bar, first, end, 0);
          prefetch_range(a.stiffness, first, end, 0);
        };
        prefetch_law_state(0);
        for (unsigned int i0 = 0; i0 < W; i0 += segment)
        {
          const unsigned int n = std::min(segment, W - i0);
          const std::size_t  g = i0 / segment;
          prefetch_law_state(g + 1);
          double(*P[n_sets])[span_entries];
          double(*F[n_sets])[segment];
          for (unsigned int s = 0; s < 3; ++s)
          {
            P[s]     = buffers.positions(h_row, g)[s];
            P[s + 3] = buffers.positions(h_up, g)[s];
            F[s]     = buffers.forces(h_row, g)[s];
            F[s + 3] = buffers.forces(h_up, g)[s];
          }

          // Positions of the columns [i0, i0 + n] (the bars reach i + 1) of
          // this row and the next. Row r has S nodes per column (2 in the
          // top row) and ends after its last column's corners.
          const auto nodes_from = [&](const std::size_t  r,
                                      const unsigned int first,
                                      const unsigned int end_column)
          {
            const unsigned int S = r == ny ? 2 : 3;
            const unsigned int e = std::min(S * end_column, S * W - (S - 2));
            return e > S * first ? e - S * first : 0u;
          };
          if (!carried)
            split(row,
                  nodes_from(row, i0, i0 + n + 1),
                  x + 3 * (stride(row) * std::size_t(i0)),
                  buffers.positions(h_row, g));
          if (row < ny)
            split(row + 1,
                  nodes_from(row + 1, i0, i0 + n + 1),
                  x + 3 * (R + stride(row + 1) * std::size_t(i0)),
                  buffers.positions(h_up, g));

          // The bar forces, family by family.
          for (unsigned int f = 0; f < StructuredRows::n_families; ++f)
          {
            const Family &fam = families[f];
            if (!a_side && !(up && reaches_up(f)))
              continue;
            const unsigned int len = shape.length[f];
            const unsigned int nf  = len > i0 ? std::min(n, len - i0) : 0;
            const std::size_t  s0
              = shape.offset[g * StructuredRows::n_families + f];
            const double l0
              = fam.diagonal ? shape.diagonal_length : shape.edge_length;
            double *tx = w.t[f][0] + first_column,
                   *ty = w.t[f][1] + first_column,
                   *tz = w.t[f][2] + first_column;
            const double dz_family
              = shape.layer_z[fam.b % 3] - shape.layer_z[fam.a % 3];
            // The coordinates of the bars' two ends, column by column.
            const double *xa = P[fam.a][0], *ya = P[fam.a][1],
                         *za = P[fam.a][2], *xb = P[fam.b][0] + fam.shift,
                         *yb = P[fam.b][1] + fam.shift,
                         *zb = P[fam.b][2] + fam.shift;
            const auto pass
              = [&](auto with_k, auto plane) __attribute__((always_inline))
            {
              return family_loop<decltype(with_k)::value,
                                 decltype(plane)::value>(nf,
                                                         xa,
                                                         ya,
                                                         za,
                                                         xb,
                                                         yb,
                                                         zb,
                                                         l0,
                                                         dz_family,
                                                         a.factor + s0,
                                                         a.stiffness + s0,
                                                         a.limit + s0,
                                                         tx,
                                                         ty,
                                                         tz);
            };
            // With bars past their limit: the law in the vector loop for
            // the damaged ones, flags for the others.
            const std::uint32_t *bars = shape.bar_of_slot + s0;
            const auto law_pass = [&](auto plane) __attribute__((always_inline))
            {
              return family_law_loop<decltype(plane)::value>(
                nf,
                xa,
                ya,
                za,
                xb,
                yb,
                zb,
                l0,
                dz_family,
                a.factor + s0,
                a.stiffness + s0,
                a.limit + s0,
                bars,
                a.kappa + shape.first_bar,
                a.eps_p + shape.first_bar,
                a.eps_r + shape.first_bar,
                w.kappa_new,
                tx,
                ty,
                tz);
            };
            // A family that had bars past their limit in the last step
            // (a crack opening, a damaged bar stretched on) takes the law
            // pass at once; the others the fast pass first. The hint only
            // saves a pass: both give the same forces.
            unsigned char &hint
              = shape.law_hints[g * StructuredRows::n_families + f];
            // Whether the law pass ran, and whether it left bars for the law.
            enum : int
            {
              law_pass_ran = 1,
              bars_for_law = 2
            };
            const auto passes = [&](auto plane) __attribute__((always_inline))
            {
              if (!hint)
              {
                const int found = pass(std::false_type(), plane);
                if (!(found & law_bars))
                {
                  if (found & compressed_bars)
                    pass(std::true_type(), plane);
                  return 0;
                }
              }
              const LawPass r = law_pass(plane);
              broke += r.broke;
              hint = r.past_limit;
              return law_pass_ran | (r.for_law ? bars_for_law : 0);
            };
            prefetch_ahead(a.factor + s0, nf);
            prefetch_ahead(a.limit + s0, nf);
            const int done = a.plane_strain ? passes(std::true_type())
                                            : passes(std::false_type());
            if (done & law_pass_ran)
            {
              // The new kappa of the family's bars.
              double *kappa = a.kappa + shape.first_bar;
              for (unsigned int q = 0; q < nf; ++q)
                kappa[bars[q]] = w.kappa_new[q];
            }
            if (done & bars_for_law)
            {
              // The law for the bars flagged for it, skipping eight flags
              // at a time.
              law_flags(nf,
                        xa,
                        ya,
                        za,
                        xb,
                        yb,
                        zb,
                        l0,
                        a.limit + s0,
                        bars,
                        a.kappa + shape.first_bar,
                        a.eps_p + shape.first_bar,
                        w.past);
              for (unsigned int q = 0; q < nf; ++q)
              {
                if (q % 8 == 0)
                {
                  std::uint64_t eight;
                  std::memcpy(&eight, w.past + q, sizeof(eight));
                  if (eight == 0)
                  {
                    q += 7;
                    continue;
                  }
                }
                if (!w.past[q])
                  continue;
                const auto [dx, dy, dz, l]
                  = bar_vector<false>(q, xa, ya, za, xb, yb, zb, 0.0);
                const double      e = l - l0;
                const std::size_t slot
                  = shape.rows->row_first_bar(row) + s0 + q;
                const double g
                  = law.tension(shape.rows->bar(row, slot), slot, e) / l;
                tx[q] = g * dx;
                ty[q] = g * dy;
                tz[q] = g * dz;
              }
            }
            if (energies)
            {
              const auto terms = [&](auto plane) __attribute__((always_inline))
              {
                family_energies<decltype(plane)::value>(nf,
                                                        xa,
                                                        ya,
                                                        za,
                                                        xb,
                                                        yb,
                                                        zb,
                                                        l0,
                                                        dz_family,
                                                        a.factor + s0,
                                                        a.stiffness + s0,
                                                        a.limit + s0,
                                                        row_energy_terms.data()
                                                          + s0);
              };
              if (a.plane_strain)
                terms(std::true_type());
              else
                terms(std::false_type());
            }
            // No bar: a zero that leaves the sums unchanged (see above).
            for (unsigned int q = nf; q < n; ++q)
            {
              const bool   a_exists = columns(fam.a) > i0 + q;
              const double zero     = a_exists ? -0.0 : 0.0;
              tx[q] = ty[q] = tz[q] = zero;
            }
          }

          // The forces of the nodes, in the bar list's order.
          const auto nodes_of = [&](const unsigned int s) -> unsigned int
          {
            const unsigned int c = columns(s);
            return c > i0 ? std::min(n, c - i0) : 0;
          };
          // The forces of the row's nodes and of the next row's.
          const unsigned int m_row = nodes_from(row, i0, i0 + n);
          const unsigned int m_up
            = row < ny ? nodes_from(row + 1, i0, i0 + n) : 0;
          double *f_row
            = a_side ? a.f_row + 3 * (stride(row) * std::size_t(i0)) : nullptr;
          double *f_up
            = up ? a.f_up + 3 * (stride(row + 1) * std::size_t(i0)) : nullptr;
          if (a_side && !carried)
            split(row, m_row, f_row, buffers.forces(h_row, g));
          if (keep)
            // The next row's sums start here (its forces are zero).
            for (unsigned int s = 3; s < n_sets; ++s)
              for (unsigned int d = 0; d < 3; ++d)
                std::fill(F[s][d], F[s][d] + n, 0.0);
          else if (up)
            split(row + 1, m_up, f_up, buffers.forces(h_up, g));
          for (unsigned int d = 0; d < 3; ++d)
          {
            // Family f at the column (left = 0) or at the one before.
            const auto T = [&](const unsigned int f, const unsigned int left) {
              return static_cast<const double *>(w.t[f][d] + first_column
                                                 - left);
            };
            using A2 = std::array<const double *, 2>;
            using A3 = std::array<const double *, 3>;
            using A4 = std::array<const double *, 4>;
            if (a_side)
            {
              add_in_order(nodes_of(c0),
                           F[c0][d],
                           A2{T(2, 1), T(7, 1)},
                           A4{T(0, 0), T(1, 0), T(2, 0), T(3, 0)});
              add_in_order(nodes_of(c1),
                           F[c1][d],
                           A3{T(5, 1), T(8, 1), T(0, 0)},
                           A3{T(4, 0), T(5, 0), T(6, 0)});
              add_in_order(nodes_of(centre),
                           F[centre][d],
                           A3{T(9, 1), T(1, 0), T(4, 0)},
                           std::array<const double *, 8>{T(7, 0),
                                                         T(8, 0),
                                                         T(9, 0),
                                                         T(10, 0),
                                                         T(11, 0),
                                                         T(12, 0),
                                                         T(13, 0),
                                                         T(14, 0)});
            }
            if (up)
            {
              const std::array<const double *, 0> none{};
              add_in_order(nodes_of(c0_up),
                           F[c0_up][d],
                           A3{T(13, 1), T(3, 0), T(10, 0)},
                           none);
              add_in_order(nodes_of(c1_up),
                           F[c1_up][d],
                           A3{T(14, 1), T(6, 0), T(11, 0)},
                           none);
              add_in_order(nodes_of(centre_up),
                           F[centre_up][d],
                           std::array<const double *, 1>{T(12, 0)},
                           none);
            }
          }
          if (a_side)
            join(row, m_row, buffers.forces(h_row, g), f_row);
          if (up && !keep)
            join(row + 1, m_up, buffers.forces(h_up, g), f_up);

          // Carry the last column over to the next segment.
          for (unsigned int f = 0; f < StructuredRows::n_families; ++f)
            for (unsigned int d = 0; d < 3; ++d)
              w.t[f][d][first_column - 1] = w.t[f][d][first_column - 1 + n];
        }
        if (energies)
        {
          // In bar order from 0, as LatticeDynamics::energies() sums a
          // chunk's bars: the same bits.
          double sum = 0.0;
          for (std::size_t b = 0; b < shape.n_bars; ++b)
            sum += row_energy_terms[shape.slot_of_bar[b]];
          *a.elastic_energy = sum;
        }
        buffers.owner      = keep ? a.owner : nullptr;
        buffers.row        = row + 1;
        buffers.generation = a.generation;
        buffers.half       = h_up;
        return broke;
      }

      // row_forces_body() for each instruction set.
#define LDEMFEM_ROW_KERNEL(suffix, attribute)                             \
  attribute std::size_t row_forces_##suffix(const RowShape            &s, \
                                            const StructuredRows::Row &a, \
                                            PastLimitLaw              &l) \
  {                                                                       \
    return row_forces_body(s, a, l);                                      \
  }
      LDEMFEM_FOR_EACH_INSTRUCTION_SET(LDEMFEM_ROW_KERNEL)
#undef LDEMFEM_ROW_KERNEL

      /// The row kernel for this processor.
      const auto row_forces_kernel = LDEMFEM_CHOOSE(row_forces);
    } // namespace

    std::size_t
    StructuredRows::row_forces(const std::size_t row,
                               const Row        &arrays,
                               PastLimitLaw     &law)
    {
      const unsigned int type = row_type(row);
      const RowShape     shape{this,
                           row,
                           nx,
                           ny,
                           edge_length,
                           diagonal_length,
                           layer_zs.data(),
                           length[type].data(),
                           offset[type].data(),
                           bar_of_slot[type].data(),
                           slot_of_bar[type].data(),
                           first_bar[row],
                           law_hints.data() + row * hints_per_row(),
                           first_bar[row + 1] - first_bar[row]};
      return row_forces_kernel(shape, arrays, law);
    }

  } // namespace time_integration
} // namespace ldemfem
