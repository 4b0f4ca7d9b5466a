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
      return column_start[j * (module_grid.n_x + 1) + i] + k;
    }

    std::uint32_t
    Lattice::centre_node(const unsigned int i,
                         const unsigned int j,
                         const unsigned int k) const
    {
      return column_start[j * (module_grid.n_x + 1) + i] + module_grid.n_z + 1
             + k;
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

    Lattice::Lattice(const ModuleGrid &g,
                     const double      poissons_ratio,
                     const double      density,
                     const bool        platen_links)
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
      if (c.nodes > 0xffffffffull)
        throw std::invalid_argument("lattice too large for 32-bit node ids");

      const unsigned int nx = g.n_x, ny = g.n_y, nz = g.n_z;
      const double       L = g.module_size;

      // Node numbering: grid columns, y outer, x inner.
      column_start.resize((nx + 1) * (ny + 1) + 1);
      std::uint32_t next = 0;
      for (unsigned int j = 0; j <= ny; ++j)
        for (unsigned int i = 0; i <= nx; ++i)
        {
          column_start[j * (nx + 1) + i] = next;
          next += (nz + 1) + ((i < nx && j < ny) ? nz : 0);
        }
      column_start.back() = next;

      reference_position.resize(3 * c.nodes);
      mass.resize(c.nodes);
      node_kind.resize(c.nodes);
      const double module_mass = density * L * L * L;
      const auto   sharing     = [](unsigned int i, unsigned int n)
      { return (i > 0 ? 1u : 0u) + (i < n ? 1u : 0u); };
      for (unsigned int j = 0; j <= ny; ++j)
        for (unsigned int i = 0; i <= nx; ++i)
        {
          for (unsigned int k = 0; k <= nz; ++k)
          {
            const std::uint32_t n         = corner_node(i, j, k);
            reference_position[3 * n + 0] = i * L;
            reference_position[3 * n + 1] = j * L;
            reference_position[3 * n + 2] = k * L;
            const unsigned int m
              = sharing(i, nx) * sharing(j, ny) * sharing(k, nz);
            mass[n]      = 0.5 * module_mass * m / 8.0;
            node_kind[n] = NodeKind::corner;
          }
          if (i < nx && j < ny)
            for (unsigned int k = 0; k < nz; ++k)
            {
              const std::uint32_t n         = centre_node(i, j, k);
              reference_position[3 * n + 0] = (i + 0.5) * L;
              reference_position[3 * n + 1] = (j + 0.5) * L;
              reference_position[3 * n + 2] = (k + 0.5) * L;
              mass[n]                       = 0.5 * module_mass;
              node_kind[n]                  = NodeKind::centre;
            }
        }

      std::vector<BarRecord> bars;
      bars.reserve(c.bars);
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
            // An edge shared by m of the 4 modules around it has m/4 A_l.
            if (i < nx)
              add(n,
                  corner_node(i + 1, j, k),
                  BarKind::edge,
                  sharing(j, ny) * sharing(k, nz) / 4.0f);
            if (j < ny)
              add(n,
                  corner_node(i, j + 1, k),
                  BarKind::edge,
                  sharing(i, nx) * sharing(k, nz) / 4.0f);
            if (k < nz)
              add(n,
                  corner_node(i, j, k + 1),
                  BarKind::edge,
                  sharing(i, nx) * sharing(j, ny) / 4.0f);
          }
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
          for (unsigned int k = 0; k < nz; ++k)
          {
            const std::uint32_t n = centre_node(i, j, k);
            if (i + 1 < nx)
              add(n, centre_node(i + 1, j, k), BarKind::centre_link, 1.0f);
            if (j + 1 < ny)
              add(n, centre_node(i, j + 1, k), BarKind::centre_link, 1.0f);
            if (k + 1 < nz)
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
      rest_length.resize(bars.size());
      area.resize(bars.size());
      const double diagonal_length = 0.5 * std::sqrt(3.0) * L;
      for (std::size_t b = 0; b < bars.size(); ++b)
      {
        bar_nodes[2 * b]     = bars[b].a;
        bar_nodes[2 * b + 1] = bars[b].b;
        bar_kind[b]          = bars[b].kind;
        if (bars[b].kind == BarKind::diagonal)
        {
          rest_length[b] = diagonal_length;
          area[b]        = module_area.diagonal;
        }
        else
        {
          rest_length[b] = L;
          area[b]        = module_area.longitudinal * bars[b].area_factor;
        }
      }
      module_nodes = mass.size();
      module_bars  = rest_length.size();

      if (platen_links)
        {
          // Exact sizes: growing by push_back would double the capacity.
          const std::size_t n_platen = 2 * std::size_t(nx) * nz;
          reference_position.reserve(reference_position.size() + 3 * n_platen);
          mass.reserve(mass.size() + n_platen);
          node_kind.reserve(node_kind.size() + n_platen);
          bar_nodes.reserve(bar_nodes.size() + 2 * n_platen);
          bar_kind.reserve(bar_kind.size() + n_platen);
          rest_length.reserve(rest_length.size() + n_platen);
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
              rest_length.push_back(0.5 * L);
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
             + rest_length.capacity() * sizeof(double)
             + area.capacity() * sizeof(double)
             + column_start.capacity() * sizeof(std::uint32_t);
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
