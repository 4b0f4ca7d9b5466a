#include <ldemfem/lattice/lattice.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace lattice
  {
    ModuleAreas
    module_areas(const double poissons_ratio, const double module_size)
    {
      if (!(poissons_ratio > 0.0 && poissons_ratio < 0.5))
        throw std::invalid_argument("Poisson's ratio must lie in (0, 0.5), got "
                                    + std::to_string(poissons_ratio));
      ModuleAreas a;
      a.delta        = 9.0 * poissons_ratio / (4.0 - 8.0 * poissons_ratio);
      a.phi          = (9.0 + 8.0 * a.delta) / (18.0 + 24.0 * a.delta);
      a.longitudinal = a.phi * module_size * module_size;
      a.diagonal
        = 2.0 / std::sqrt(3.0) * a.delta * a.phi * module_size * module_size;
      return a;
    }

    std::array<double, 3>
    effective_cubic_stiffness(const double poissons_ratio)
    {
      const ModuleAreas a   = module_areas(poissons_ratio, 1.0);
      const double      c12 = 8.0 * a.delta * a.phi / 9.0;
      return {{2.0 * a.phi + c12, c12, c12}};
    }

    Lattice::Counts
    Lattice::counts(const ModuleGrid &g)
    {
      const std::size_t nx = g.n_x, ny = g.n_y, nz = g.n_z;
      Counts            c;
      c.corners = (nx + 1) * (ny + 1) * (nz + 1);
      c.centres = nx * ny * nz;
      c.nodes   = c.corners + c.centres;
      c.edges   = nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1)
                + (nx + 1) * (ny + 1) * nz;
      c.centre_links
        = (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1);
      c.diagonals = 8 * nx * ny * nz;
      c.bars      = c.edges + c.centre_links + c.diagonals;
      return c;
    }

    std::uint32_t
    Lattice::corner_node(const unsigned int i,
                         const unsigned int j,
                         const unsigned int k) const
    {
      return corner_id[(std::size_t(k) * (module_grid.n_y + 1) + j)
                         * (module_grid.n_x + 1)
                       + i];
    }

    std::uint32_t
    Lattice::centre_node(const unsigned int i,
                         const unsigned int j,
                         const unsigned int k) const
    {
      return centre_id[(std::size_t(k) * module_grid.n_y + j) * module_grid.n_x
                       + i];
    }

    namespace
    {
      struct BarRecord
      {
        std::uint32_t a, b;
        float         area_factor;
        BarKind       kind;
      };
    } // namespace

    Lattice::Lattice(const ModuleGrid        &g,
                     const double             poissons_ratio,
                     const double             density,
                     const bool               platen_links,
                     const std::vector<bool> &module_present)
      : module_area(module_areas(poissons_ratio, g.module_size))
      , module_grid(g)
    {
      if (g.n_x == 0 || g.n_y == 0 || g.n_z == 0)
        throw std::invalid_argument("a lattice needs at least one module "
                                    "in every direction");
      if (!(g.module_size > 0.0))
        throw std::invalid_argument("module size must be positive");
      if (!(density > 0.0))
        throw std::invalid_argument("density must be positive");
      const Counts c = counts(g);

      const unsigned int nx = g.n_x, ny = g.n_y, nz = g.n_z;
      const double       L = g.module_size;

      // Which modules exist (all, unless a mask is given).
      const std::size_t n_modules = std::size_t(nx) * ny * nz;
      if (!module_present.empty() && module_present.size() != n_modules)
        throw std::invalid_argument("the module mask needs one entry per "
                                    "module");
      const auto present = [&](int i, int j, int k) -> unsigned int
      {
        if (i < 0 || j < 0 || k < 0 || i >= int(nx) || j >= int(ny)
            || k >= int(nz))
          return 0;
        return module_present.empty()                               ? 1
               : module_present[(std::size_t(k) * ny + j) * nx + i] ? 1
                                                                    : 0;
      };
      // Number of existing modules around a corner (of 8), an edge (of 4).
      const auto corner_sharing = [&](int i, int j, int k)
      {
        unsigned int m = 0;
        for (int d = 0; d < 8; ++d)
          m += present(i - (d & 1), j - ((d >> 1) & 1), k - (d >> 2));
        return m;
      };

      // Node numbering: grid columns (y outer, x inner), in each column the
      // corners from z = 0 up, then the centres; nodes of no existing module
      // are left out.
      corner_id.assign(std::size_t(nx + 1) * (ny + 1) * (nz + 1), invalid_node);
      centre_id.assign(n_modules, invalid_node);
      const double module_mass = density * L * L * L;
      reference_position.reserve(3 * c.nodes); // an upper bound with a mask
      mass.reserve(c.nodes);
      node_kind.reserve(c.nodes);
      for (unsigned int j = 0; j <= ny; ++j)
        for (unsigned int i = 0; i <= nx; ++i)
        {
          for (unsigned int k = 0; k <= nz; ++k)
          {
            const unsigned int m = corner_sharing(i, j, k);
            if (m == 0)
              continue;
            corner_id[(std::size_t(k) * (ny + 1) + j) * (nx + 1) + i]
              = mass.size();
            reference_position.push_back(i * L);
            reference_position.push_back(j * L);
            reference_position.push_back(k * L);
            mass.push_back(0.5 * module_mass * m / 8.0);
            node_kind.push_back(NodeKind::corner);
          }
          for (unsigned int k = 0; k < nz; ++k)
            if (present(i, j, k))
            {
              centre_id[(std::size_t(k) * ny + j) * nx + i] = mass.size();
              reference_position.push_back((i + 0.5) * L);
              reference_position.push_back((j + 0.5) * L);
              reference_position.push_back((k + 0.5) * L);
              mass.push_back(0.5 * module_mass);
              node_kind.push_back(NodeKind::centre);
            }
        }
      if (mass.size() >= invalid_node)
        throw std::invalid_argument("lattice too large for 32-bit node ids");
      if (mass.empty())
        throw std::invalid_argument("the module mask leaves no module");
      reference_position.shrink_to_fit();
      mass.shrink_to_fit();
      node_kind.shrink_to_fit();

      std::vector<BarRecord> bars;
      bars.reserve(c.bars); // an upper bound with a mask
      const auto add
        = [&bars](std::uint32_t a, std::uint32_t b, BarKind kind, float factor)
      {
        bars.push_back({std::min(a, b), std::max(a, b), factor, kind});
      };
      for (unsigned int j = 0; j <= ny; ++j)
        for (unsigned int i = 0; i <= nx; ++i)
          for (unsigned int k = 0; k <= nz; ++k)
          {
            const std::uint32_t n = corner_node(i, j, k);
            if (n == invalid_node)
              continue;
            // An edge shared by m of the 4 modules around it has m/4 A_l.
            const int    I = i, J = j, K = k;
            unsigned int m;
            if (i < nx
                && (m = present(I, J - 1, K - 1) + present(I, J, K - 1)
                        + present(I, J - 1, K) + present(I, J, K))
                     > 0)
              add(n, corner_node(i + 1, j, k), BarKind::edge, m / 4.0f);
            if (j < ny
                && (m = present(I - 1, J, K - 1) + present(I, J, K - 1)
                        + present(I - 1, J, K) + present(I, J, K))
                     > 0)
              add(n, corner_node(i, j + 1, k), BarKind::edge, m / 4.0f);
            if (k < nz
                && (m = present(I - 1, J - 1, K) + present(I, J - 1, K)
                        + present(I - 1, J, K) + present(I, J, K))
                     > 0)
              add(n, corner_node(i, j, k + 1), BarKind::edge, m / 4.0f);
          }
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
          for (unsigned int k = 0; k < nz; ++k)
          {
            if (!present(i, j, k))
              continue;
            const std::uint32_t n = centre_node(i, j, k);
            if (present(i + 1, j, k))
              add(n, centre_node(i + 1, j, k), BarKind::centre_link, 1.0f);
            if (present(i, j + 1, k))
              add(n, centre_node(i, j + 1, k), BarKind::centre_link, 1.0f);
            if (present(i, j, k + 1))
              add(n, centre_node(i, j, k + 1), BarKind::centre_link, 1.0f);
            for (unsigned int d = 0; d < 8; ++d)
              add(n,
                  corner_node(i + (d & 1), j + ((d >> 1) & 1), k + (d >> 2)),
                  BarKind::diagonal,
                  1.0f);
          }
      std::sort(bars.begin(),
                bars.end(),
                [](const BarRecord &p, const BarRecord &q)
                { return p.a < q.a || (p.a == q.a && p.b < q.b); });

      bar_nodes.resize(2 * bars.size());
      bar_kind.resize(bars.size());
      area.resize(bars.size());
      kind_rest_length = {L, L, 0.5 * std::sqrt(3.0) * L, 0.5 * L};
      for (std::size_t b = 0; b < bars.size(); ++b)
      {
        bar_nodes[2 * b]     = bars[b].a;
        bar_nodes[2 * b + 1] = bars[b].b;
        bar_kind[b]          = bars[b].kind;
        area[b]              = bars[b].kind == BarKind::diagonal
                                 ? module_area.diagonal
                                 : module_area.longitudinal * bars[b].area_factor;
      }
      module_nodes = mass.size();
      module_bars  = bar_kind.size();

      if (platen_links)
      {
        // Exact sizes: growing by push_back would double the capacity.
        const std::size_t n_platen = 2 * std::size_t(nx) * nz; // at most
        reference_position.reserve(reference_position.size() + 3 * n_platen);
        mass.reserve(mass.size() + n_platen);
        node_kind.reserve(node_kind.size() + n_platen);
        bar_nodes.reserve(bar_nodes.size() + 2 * n_platen);
        bar_kind.reserve(bar_kind.size() + n_platen);
        area.reserve(area.size() + n_platen);
      }
      if (platen_links)
        for (const unsigned int face : {0u, ny})
          for (unsigned int i = 0; i < nx; ++i)
            for (unsigned int k = 0; k < nz; ++k)
            {
              const unsigned int  row = face == 0 ? 0 : ny - 1;
              const std::uint32_t p   = mass.size();
              reference_position.push_back((i + 0.5) * L);
              reference_position.push_back(face * L);
              reference_position.push_back((k + 0.5) * L);
              mass.push_back(0.0);
              node_kind.push_back(NodeKind::platen);
              bar_nodes.push_back(centre_node(i, row, k));
              bar_nodes.push_back(p);
              bar_kind.push_back(BarKind::platen_link);
              area.push_back(module_area.longitudinal);
            }
    }

    std::size_t
    Lattice::memory_consumption() const
    {
      return reference_position.capacity() * sizeof(double)
             + mass.capacity() * sizeof(double)
             + node_kind.capacity() * sizeof(NodeKind)
             + bar_nodes.capacity() * sizeof(std::uint32_t)
             + bar_kind.capacity() * sizeof(BarKind)
             + area.capacity() * sizeof(double)
             + corner_id.capacity() * sizeof(std::uint32_t)
             + centre_id.capacity() * sizeof(std::uint32_t);
    }

    std::vector<std::uint32_t>
    nodes_near_plane(const Lattice &lattice,
                     const Axis     axis,
                     const double   value,
                     const double   tolerance)
    {
      std::vector<std::uint32_t> nodes;
      for (std::uint32_t n = 0; n < lattice.n_nodes(); ++n)
        if (std::abs(lattice.reference_position[3 * n + axis] - value)
            <= tolerance)
          nodes.push_back(n);
      return nodes;
    }
  } // namespace lattice
} // namespace ldemfem
