// What a structured kernel could reach (doc/performance.md, "What would
// reach 3x"): a throwaway-quality but complete step of the N x N x 1
// plane-strain module lattice written for the vector units rather than for
// any lattice, to measure the attainable rate, not to be used.
//
// The same work per bar as the fast path of LatticeDynamics::step(): the
// bar vector from the two end positions, l = |d|, e = l - l0, the tension
// k (e > 0 ? s : 1) e with the bar's own secant factor s (double) and the
// test of e against its elastic limit (float), read per bar from memory;
// forces added to both ends. The same work per node: both half kicks with
// damping and the drift, fused into the row sweep. What it leaves out, and
// a real kernel would add: the law for the bars past their limit (rare), the
// damping and external-work sums, driven and follower DOFs, platen links,
// energies, threads and ranks (row blocks with halo rows, as the bar list
// has).
//
// Layout: x and y of each of the three node families (corners at z = 0, at
// z = L, centres) as separate row-major arrays (plane strain: z is fixed, so
// every bar's dz is a constant of its family); the 15 bar families of a
// module (x and y edges of both corner layers, 8 corner-centre diagonals,
// the z edge, the x and y centre links) each a unit-stride loop over the
// modules of a row, computing the bar forces into a row buffer that is then
// added to the end nodes by two unit-stride loops.
#ifndef ldemfem_benchmarks_structured_bound_h
#define ldemfem_benchmarks_structured_bound_h

#include <cmath>
#include <vector>

// Compiled for AVX-512 where the processor has it (run only there), as the
// kernel's own loops are.
#if defined(__GNUC__) && defined(__x86_64__)
#define LDEMFEM_BOUND_TARGET \
  __attribute__((target("avx512f,prefer-vector-width=512")))
#else
#define LDEMFEM_BOUND_TARGET
#endif

namespace structured_bound
{
  /// Forces of n bars of one family, a_i -> b_i; returns whether any bar is
  /// past its elastic limit.
  inline __attribute__((always_inline)) bool
  family(const int n,
         const double *__restrict xa,
         const double *__restrict ya,
         const double *__restrict xb,
         const double *__restrict yb,
         const double l0,
         const double dz2,
         const double k,
         const double *__restrict secant,
         const float *__restrict limit,
         double *__restrict tx,
         double *__restrict ty)
  {
    int past = 0;
    for (int i = 0; i < n; ++i)
    {
      const double dx = xb[i] - xa[i], dy = yb[i] - ya[i];
      const double l = std::sqrt(dx * dx + dy * dy + dz2);
      const double e = l - l0;
      const double t = k * (e > 0 ? secant[i] : 1.0) * e;
      const double g = t / l;
      tx[i]          = g * dx;
      ty[i]          = g * dy;
      past |= e > double(limit[i]);
    }
    return past != 0;
  }

  /// f += t (sign +1) or f -= t (sign -1) over n nodes.
  inline __attribute__((always_inline)) void
  accumulate(const int    n,
             const double sign,
             double *__restrict fx,
             double *__restrict fy,
             const double *__restrict tx,
             const double *__restrict ty)
  {
    for (int i = 0; i < n; ++i)
    {
      fx[i] += sign * tx[i];
      fy[i] += sign * ty[i];
    }
  }

  /// Both half kicks with damping and the drift of n nodes.
  inline __attribute__((always_inline)) void
  kick_drift(const int n,
             double *__restrict x,
             double *__restrict y,
             double *__restrict vx,
             double *__restrict vy,
             const double *__restrict fx,
             const double *__restrict fy,
             const double *__restrict inverse_mass,
             const double h,
             const double dt,
             const double implicit)
  {
    for (int i = 0; i < n; ++i)
    {
      vx[i] = (vx[i] + 2 * h * fx[i] * inverse_mass[i]) * implicit;
      vy[i] = (vy[i] + 2 * h * fy[i] * inverse_mass[i]) * implicit;
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
    }
  }

  /// The N x N x 1 lattice in the layout above.
  class Model
  {
  public:
    explicit Model(const int n)
      : N(n)
      , W(n + 1)
    {
      for (int f = 0; f < 3; ++f)
      {
        const int    size = f < 2 ? W * W : N * N;
        const int    w    = f < 2 ? W : N;
        const double o    = f < 2 ? 0.0 : 0.5;
        x[f].resize(size);
        y[f].resize(size);
        vx[f].assign(size, 0.0);
        vy[f].assign(size, 0.0);
        fx[f].assign(size, 0.0);
        fy[f].assign(size, 0.0);
        inverse_mass[f].assign(size, 1.0 / (0.5 * 2700 * L * L * L));
        for (int j = 0; j < size / w; ++j)
          for (int i = 0; i < w; ++i)
          {
            // A small uniform strain, so that every bar is loaded.
            x[f][j * w + i] = (i + o) * L * (1 - 2.5e-6);
            y[f][j * w + i] = (j + o) * L * (1 + 1e-5);
          }
      }
      secant.assign(std::size_t(15) * N * N, 1.0);
      limit.assign(std::size_t(15) * N * N, 1e-3f);
      tx.resize(W);
      ty.resize(W);
    }

    /// Bars computed per step: 15 N + 2 per row of modules, less the N
    /// centre links above the last row (the top row of corners' x and z
    /// edges are left out).
    double
    n_bars() const
    {
      return 15.0 * N * N + N;
    }

    /// One step: a sweep over the rows of modules.
    LDEMFEM_BOUND_TARGET void
    step()
    {
      const double l0e = L, l0d = L * std::sqrt(3.0) / 2, h = 1e-8, dt = 2e-8,
                   implicit = 1 / (1 + h * 10);
      for (int f = 0; f < 2; ++f)
        zero(f, 0, W);
      for (int j = 0; j < N; ++j)
      {
        const double *s = secant.data() + std::size_t(15) * N * j;
        const float  *m = limit.data() + std::size_t(15) * N * j;
        for (int f = 0; f < 2; ++f)
          zero(f, (j + 1) * W, W);
        zero(2, j * N, N);
        past       = false;
        s_row      = s;
        m_row      = m;
        double *XM = x[2].data() + j * N, *YM = y[2].data() + j * N;
        double *FXM = fx[2].data() + j * N, *FYM = fy[2].data() + j * N;
        for (int f = 0; f < 2; ++f)
        {
          double   *X = x[f].data(), *Y = y[f].data();
          double   *FX = fx[f].data(), *FY = fy[f].data();
          const int r = j * W, r1 = (j + 1) * W;
          bar(N,
              X + r,
              Y + r,
              X + r + 1,
              Y + r + 1,
              FX + r,
              FY + r,
              FX + r + 1,
              FY + r + 1,
              l0e,
              0.0,
              f);
          bar(W,
              X + r,
              Y + r,
              X + r1,
              Y + r1,
              FX + r,
              FY + r,
              FX + r1,
              FY + r1,
              l0e,
              0.0,
              2 + f);
          const int corner[4] = {r, r + 1, r1, r1 + 1};
          for (int q = 0; q < 4; ++q)
            bar(N,
                XM,
                YM,
                X + corner[q],
                Y + corner[q],
                FXM,
                FYM,
                FX + corner[q],
                FY + corner[q],
                l0d,
                L * L / 4,
                4 + 4 * f + q);
        }
        {
          const int r = j * W;
          bar(W,
              x[0].data() + r,
              y[0].data() + r,
              x[1].data() + r,
              y[1].data() + r,
              fx[0].data() + r,
              fy[0].data() + r,
              fx[1].data() + r,
              fy[1].data() + r,
              l0e,
              L * L,
              12);
        }
        bar(N - 1,
            XM,
            YM,
            XM + 1,
            YM + 1,
            FXM,
            FYM,
            FXM + 1,
            FYM + 1,
            l0e,
            0.0,
            13);
        if (j + 1 < N)
          bar(N,
              XM,
              YM,
              XM + N,
              YM + N,
              FXM,
              FYM,
              FXM + N,
              FYM + N,
              l0e,
              0.0,
              14);
        flagged += past;
        // The corners of row j and the centres of row j - 1 are final.
        for (int f = 0; f < 2; ++f)
          kick(f, j * W, W, h, dt, implicit);
        if (j > 0)
          kick(2, (j - 1) * N, N, h, dt, implicit);
      }
    }

    /// Rows of modules with a bar past its limit so far (keeps the test
    /// from being optimised away).
    long flagged = 0;

  private:
    static constexpr double L     = 0.005;
    static constexpr double k     = 75e9 * L * L / 4 / L;
    bool                    past  = false;
    const double           *s_row = nullptr;
    const float            *m_row = nullptr;

    /// One family of n bars a -> b of the present row of modules, from its
    /// slot of the row's secant factors and limits.
    LDEMFEM_BOUND_TARGET void
    bar(const int     n,
        const double *xa,
        const double *ya,
        const double *xb,
        const double *yb,
        double       *fxa,
        double       *fya,
        double       *fxb,
        double       *fyb,
        const double  l,
        const double  dz2,
        const int     slot)
    {
      past |= family(n,
                     xa,
                     ya,
                     xb,
                     yb,
                     l,
                     dz2,
                     k,
                     s_row + slot * N,
                     m_row + slot * N,
                     tx.data(),
                     ty.data());
      accumulate(n, 1.0, fxa, fya, tx.data(), ty.data());
      accumulate(n, -1.0, fxb, fyb, tx.data(), ty.data());
    }
    const int           N, W;
    std::vector<double> x[3], y[3], vx[3], vy[3], fx[3], fy[3], inverse_mass[3];
    std::vector<double> secant;
    std::vector<float>  limit;
    std::vector<double> tx, ty;

    void
    zero(const int f, const int first, const int n)
    {
      std::fill(fx[f].begin() + first, fx[f].begin() + first + n, 0.0);
      std::fill(fy[f].begin() + first, fy[f].begin() + first + n, 0.0);
    }

    LDEMFEM_BOUND_TARGET void
    kick(const int    f,
         const int    first,
         const int    n,
         const double h,
         const double dt,
         const double implicit)
    {
      kick_drift(n,
                 x[f].data() + first,
                 y[f].data() + first,
                 vx[f].data() + first,
                 vy[f].data() + first,
                 fx[f].data() + first,
                 fy[f].data() + first,
                 inverse_mass[f].data() + first,
                 h,
                 dt,
                 implicit);
    }
  };
} // namespace structured_bound

#endif
