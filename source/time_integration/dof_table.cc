#include <ldemfem/time_integration/dof_table.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace time_integration
  {
    DofTable::DofTable(const std::size_t n_dofs)
      : kinds(n_dofs, DofKind::free)
    {
    }

    void
    DofTable::set_kind(const std::size_t dof, const DofKind kind)
    {
      if (kind == DofKind::follows)
        throw std::invalid_argument("a following DOF needs its leader: "
                                    "use set_follower()");
      followers.erase(std::remove_if(followers.begin(),
                                     followers.end(),
                                     [dof](const auto &f)
                                     { return f.first == dof; }),
                      followers.end());
      kinds[dof]   = kind;
      tables_valid = false;
    }

    void
    DofTable::add_follower(const std::size_t dof, const std::size_t leader)
    {
      kinds[dof] = DofKind::follows;
      followers.emplace_back(dof, leader);
      std::sort(followers.begin(), followers.end());
      tables_valid = false;
    }

    std::size_t
    DofTable::leader_of(const std::size_t dof) const
    {
      for (const auto &[f, l] : followers)
        if (f == dof)
          return l;
      return dof;
    }

    void
    DofTable::check_masses(const std::vector<double> &mass) const
    {
      for (std::size_t i = 0; i < kinds.size(); ++i)
        if (kinds[i] == DofKind::free && !(mass[i / 3] > 0.0))
          throw std::logic_error(
            "node " + std::to_string(i / 3)
            + " has no mass but a free degree of freedom; hold it (e.g. a "
              "platen node by its grip)");
    }

    void
    DofTable::list_driven_dofs(const NodePartition           &partition,
                               const double                   displacement,
                               const loading::TiltingPlatens &platens)
    {
      driven_dofs.clear();
      for (std::size_t i = 0; i < kinds.size(); ++i)
        if (kinds[i] == DofKind::driven)
          driven_dofs.push_back(i);
      driven_force_before.resize(driven_dofs.size());
      driven_target.assign(driven_dofs.size(), displacement);
      driven_lever.assign(driven_dofs.size(), 0.0);
      driven_factor.assign(driven_dofs.size(), 1.0);
      driven_platen.assign(driven_dofs.size(), no_platen);
      for (std::size_t p = 0; p < platens.size(); ++p)
      {
        const loading::TiltingPlaten &platen = platens[p];
        const auto enter = [&](const std::vector<std::uint32_t> &nodes,
                               const std::vector<double>        &levers,
                               const unsigned int                d)
        {
          for (std::size_t i = 0; i < nodes.size(); ++i)
          {
            const std::size_t dof = 3 * std::size_t(nodes[i]) + d;
            const auto        k
              = std::lower_bound(driven_dofs.begin(), driven_dofs.end(), dof)
                - driven_dofs.begin();
            if (std::size_t(k) == driven_dofs.size() || driven_dofs[k] != dof)
              throw std::logic_error("a platen DOF is no longer driven");
            driven_lever[k]  = levers[i];
            driven_factor[k] = d == 1 && platen.pulled ? 1.0 : 0.0;
            driven_platen[k] = p;
          }
        };
        enter(platen.nodes, platen.lever_y, 1);
        enter(platen.x_nodes, platen.lever_x, 0);
      }
      const std::size_t n_chunks    = partition.n_chunks();
      const std::size_t chunk_nodes = partition.chunk_nodes;
      driven_chunk_start.assign(n_chunks + 1, driven_dofs.size());
      std::size_t k = 0;
      for (std::size_t c = 0; c < n_chunks; ++c)
      {
        while (k < driven_dofs.size() && driven_dofs[k] < 3 * c * chunk_nodes)
          ++k;
        driven_chunk_start[c] = k;
      }
    }

    void
    DofTable::cache_inverse_masses(const NodePartition       &partition,
                                   const std::size_t          n_nodes,
                                   const std::vector<double> &mass)
    {
      const std::size_t n_chunks    = partition.n_chunks();
      const std::size_t chunk_nodes = partition.chunk_nodes;
      // The chunks whose nodes all have positive masses and the same free
      // components: their kicks compute 1/m per DOF (inverse_masses() of
      // step_kernels.cc) instead of reading free_inverse_mass (24 bytes per
      // node less), which holds only the other chunks' DOFs.
      chunk_free.assign(n_chunks, general_chunk);
      inverse_mass_start.assign(n_chunks + 1, 0);
      const auto free_bits = [&](const std::size_t n)
      {
        unsigned int bits = 0;
        for (unsigned int d = 0; d < 3; ++d)
          if (kinds[3 * n + d] == DofKind::free)
            bits |= 1u << d;
        return bits;
      };
      for (std::size_t c = 0; c < n_chunks; ++c)
      {
        const std::size_t  n0    = c * chunk_nodes;
        const std::size_t  n1    = std::min(n_nodes, n0 + chunk_nodes);
        const unsigned int first = n1 > n0 ? free_bits(n0) : 0;
        bool               same  = n1 > n0;
        for (std::size_t n = n0; same && n < n1; ++n)
          same = mass[n] > 0.0 && free_bits(n) == first;
        if (same)
          chunk_free[c] = static_cast<std::uint8_t>(first);
        inverse_mass_start[c + 1]
          = inverse_mass_start[c] + (same ? 0 : 3 * (n1 - n0));
      }
      // A new vector: resizing would keep the capacity of an earlier one.
      std::vector<double>(inverse_mass_start.back()).swap(free_inverse_mass);
      for (std::size_t c = 0; c < n_chunks; ++c)
      {
        if (chunk_free[c] != general_chunk)
          continue;
        double *stored = free_inverse_mass.data() + inverse_mass_start[c];
        for (std::size_t i = 3 * c * chunk_nodes;
             i < 3 * std::min(n_nodes, (c + 1) * chunk_nodes);
             ++i)
        {
          const double m = mass[i / 3];
          *stored++      = kinds[i] == DofKind::free && m > 0.0 ? 1.0 / m : 0.0;
        }
      }
      tables_valid = true;
    }

    std::size_t
    DofTable::memory_consumption() const
    {
      const auto bytes
        = [](const auto &v) { return v.capacity() * sizeof(v[0]); };
      return bytes(kinds) + bytes(free_inverse_mass) + bytes(inverse_mass_start)
             + bytes(chunk_free) + bytes(driven_dofs)
             + bytes(driven_force_before) + bytes(driven_chunk_start)
             + bytes(followers);
    }
  } // namespace time_integration
} // namespace ldemfem
