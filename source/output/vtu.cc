#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/output/files.h>
#include <ldemfem/output/vtu.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ldemfem
{
  namespace output
  {
    namespace
    {
      const char *
      type_name(const ValueType type)
      {
        switch (type)
        {
          case ValueType::uint8:
            return "UInt8";
          case ValueType::int32:
            return "Int32";
          case ValueType::float32:
            return "Float32";
          case ValueType::float64:
            return "Float64";
        }
        return "";
      }

      std::size_t
      type_size(const ValueType type)
      {
        switch (type)
        {
          case ValueType::uint8:
            return 1;
          case ValueType::int32:
          case ValueType::float32:
            return 4;
          case ValueType::float64:
            return 8;
        }
        return 0;
      }

      const char *
      byte_order()
      {
        const std::uint16_t one = 1;
        std::uint8_t        first;
        std::memcpy(&first, &one, 1);
        return first == 1 ? "LittleEndian" : "BigEndian";
      }

      /// A block of the appended section: its bytes (not owned), or the
      /// function that computes its tuples.
      struct Block
      {
        const void *data;
        std::size_t bytes;
        TupleFill   fill;
        std::size_t n_tuples;
      };

      /// Writes the XML header while it lays out the appended blocks.
      class Layout
      {
      public:
        void
        array(std::ostream    &xml,
              const DataArray &a,
              const char      *indent,
              const bool       tuples_attribute = false)
        {
          xml << indent << "<DataArray type=\"" << type_name(a.type)
              << "\" Name=\"" << a.name << "\"";
          if (a.n_components != 1)
            xml << " NumberOfComponents=\"" << a.n_components << "\"";
          if (tuples_attribute)
            xml << " NumberOfTuples=\"" << a.n_tuples << "\"";
          xml << " format=\"appended\" offset=\"" << offset << "\"/>\n";
          if (a.data == nullptr && !a.fill)
            throw std::logic_error("write_vtu: array '" + a.name
                                   + "' has neither data nor a fill function");
          const Block block{a.data,
                            a.n_tuples * a.n_components * type_size(a.type),
                            a.data == nullptr ? a.fill : nullptr,
                            a.n_tuples};
          blocks.push_back(block);
          offset += sizeof(std::uint64_t) + block.bytes;
        }

        std::vector<Block> blocks;
        std::uint64_t      offset = 0;
      };

      /// Write @p bytes, throwing with @p path if the stream fails.
      void
      put(std::ofstream     &out,
          const void        *data,
          const std::size_t  bytes,
          const std::string &path)
      {
        out.write(static_cast<const char *>(data),
                  static_cast<std::streamsize>(bytes));
        if (!out)
          throw std::runtime_error("cannot write '" + path + "'");
      }
    } // namespace

    void
    write_vtu(const std::string &path,
              const LinePiece   &piece,
              const std::size_t  buffer_bytes)
    {
      if (piece.n_points
          >= std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw std::runtime_error("write_vtu: too many points for Int32 "
                                 "connectivity in '"
                                 + path + "'");
      // Offsets and types of the line cells.
      const TupleFill offsets
        = [](const std::size_t first, const std::size_t count, void *out)
      {
        auto *o = static_cast<std::int32_t *>(out);
        for (std::size_t c = 0; c < count; ++c)
          o[c] = static_cast<std::int32_t>(2 * (first + c + 1));
      };
      const TupleFill types
        = [](const std::size_t, const std::size_t count, void *out)
      { std::memset(out, 3, count); }; // VTK_LINE

      std::ostringstream xml;
      Layout             layout;
      xml << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\""
          << byte_order() << "\" header_type=\"UInt64\">\n"
          << "  <UnstructuredGrid>\n";
      if (!piece.field_data.empty())
      {
        xml << "    <FieldData>\n";
        for (const auto &a : piece.field_data)
          layout.array(xml, a, "      ", true);
        xml << "    </FieldData>\n";
      }
      xml << "    <Piece NumberOfPoints=\"" << piece.n_points
          << "\" NumberOfCells=\"" << piece.n_cells << "\">\n";
      xml << "      <PointData>\n";
      for (const auto &a : piece.point_data)
        layout.array(xml, a, "        ");
      xml << "      </PointData>\n      <CellData>\n";
      for (const auto &a : piece.cell_data)
        layout.array(xml, a, "        ");
      xml << "      </CellData>\n      <Points>\n";
      layout.array(
        xml,
        {"Points", ValueType::float64, 3, piece.points, piece.n_points},
        "        ");
      xml << "      </Points>\n      <Cells>\n";
      // The point indices are below 2^31, so their uint32 bits are Int32.
      layout.array(
        xml,
        {"connectivity", ValueType::int32, 1, piece.lines, 2 * piece.n_cells},
        "        ");
      layout.array(
        xml,
        {"offsets", ValueType::int32, 1, nullptr, piece.n_cells, offsets},
        "        ");
      layout.array(
        xml,
        {"types", ValueType::uint8, 1, nullptr, piece.n_cells, types},
        "        ");
      xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
          << "  <AppendedData encoding=\"raw\">\n_";

      const std::string tmp = path + ".tmp";
      {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
          throw std::runtime_error("cannot open '" + tmp + "' for writing");
        const std::string header = xml.str();
        put(out, header.data(), header.size(), tmp);
        std::vector<double> buffer; // doubles: aligned for every type
        for (const Block &block : layout.blocks)
        {
          const std::uint64_t bytes = block.bytes;
          put(out, &bytes, sizeof(bytes), tmp);
          if (bytes == 0)
            continue;
          if (block.fill == nullptr)
          {
            put(out, block.data, block.bytes, tmp);
            continue;
          }
          const std::size_t tuple_bytes = block.bytes / block.n_tuples;
          const std::size_t per_fill
            = std::max<std::size_t>(1, buffer_bytes / tuple_bytes);
          buffer.resize((per_fill * tuple_bytes + sizeof(double) - 1)
                        / sizeof(double));
          for (std::size_t first = 0; first < block.n_tuples; first += per_fill)
          {
            const std::size_t count
              = std::min(per_fill, block.n_tuples - first);
            block.fill(first, count, buffer.data());
            put(out, buffer.data(), count * tuple_bytes, tmp);
          }
        }
        const std::string footer = "\n  </AppendedData>\n</VTKFile>\n";
        put(out, footer.data(), footer.size(), tmp);
        out.close();
        if (!out)
          throw std::runtime_error("cannot write '" + tmp + "'");
      }
      move_into_place(tmp, path);
    }

    void
    TimeRecord::add(const double       time,
                    const std::string &file,
                    const unsigned int part)
    {
      list.push_back({time, part, file});
    }

    void
    TimeRecord::write(const std::string &path) const
    {
      std::ostringstream xml;
      xml << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
          << byte_order() << "\">\n  <Collection>\n";
      for (const auto &e : list)
      {
        char time[32];
        std::snprintf(time, sizeof(time), "%.17g", e.time);
        xml << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\""
            << e.part << "\" file=\"" << e.file << "\"/>\n";
      }
      xml << "  </Collection>\n</VTKFile>\n";
      write_file_atomically(path, xml.str());
    }

    template <typename T, typename Get>
    DataArray
    LatticeFields::bar_array(const char *name, const ValueType type, Get get)
    {
      return {name,
              type,
              1,
              nullptr,
              dynamics.lattice.n_bars(),
              [this,
               get](const std::size_t first, const std::size_t count, void *out)
              {
                T *values = static_cast<T *>(out);
                for (std::size_t b = 0; b < count; ++b)
                  values[b] = get(bar_values(first + b));
              }};
    }

    LatticeFields::BarValues
    LatticeFields::bar_values(const std::size_t b) const
    {
      const lattice::Lattice &lattice = dynamics.lattice;
      const double           *x       = dynamics.position.data();
      const std::size_t       a = 3 * std::size_t(lattice.bar_nodes[2 * b]);
      const std::size_t       c = 3 * std::size_t(lattice.bar_nodes[2 * b + 1]);
      const double            dx = x[c] - x[a], dy = x[c + 1] - x[a + 1],
                   dz = x[c + 2] - x[a + 2];
      const double l  = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double l0 = lattice.rest_length(b);
      const double e  = (l - l0) / l0;
      const time_integration::BarStates &bars = dynamics.bar_states();
      const double eps_p = bars.eps_p()[b], eps_r = bars.eps_r()[b];
      // Copies: evaluating the law must not change the history.
      double       kappa = bars.kappa()[b];
      const double s_now = constitutive::secant_factor(e, kappa, eps_p, eps_r);
      double       history = bars.kappa()[b];
      const double s_history
        = constitutive::secant_factor(history, history, eps_p, eps_r);
      BarValues v;
      v.state = static_cast<std::uint8_t>(
        constitutive::bar_state(bars.kappa()[b], eps_p, eps_r));
      v.damage = static_cast<float>(1.0 - s_history);
      v.strain = static_cast<float>(e);
      v.force  = static_cast<float>(bars.stiffness()[b] * s_now * (l - l0));
      return v;
    }

    LatticeFields::LatticeFields(
      const time_integration::LatticeDynamics &dynamics,
      const double                             time,
      const std::size_t                        step,
      const double                             grip_displacement,
      const double                             stress)
      : dynamics(dynamics)
      , time_value(time)
      , step_value(static_cast<double>(step))
      , grip_value(grip_displacement)
      , stress_value(stress)
    {
      const lattice::Lattice &lattice = dynamics.lattice;
      const std::size_t       n_nodes = lattice.n_nodes();
      const std::size_t       n_bars  = lattice.n_bars();

      const TupleFill displacement
        = [this](const std::size_t first, const std::size_t count, void *out)
      {
        const double *x = this->dynamics.position.data();
        const double *X = this->dynamics.lattice.reference_position.data();
        auto         *u = static_cast<double *>(out);
        for (std::size_t i = 0; i < 3 * count; ++i)
          u[i] = x[3 * first + i] - X[3 * first + i];
      };
      // The kinds are one-byte enums: their arrays are the UInt8 data.
      static_assert(sizeof(lattice::NodeKind) == 1
                    && sizeof(lattice::BarKind) == 1);

      vtu_piece.points     = lattice.reference_position.data();
      vtu_piece.n_points   = n_nodes;
      vtu_piece.lines      = lattice.bar_nodes.data();
      vtu_piece.n_cells    = n_bars;
      vtu_piece.point_data = {
        {"displacement", ValueType::float64, 3, nullptr, n_nodes, displacement},
        {"node_kind", ValueType::uint8, 1, lattice.node_kind.data(), n_nodes}};
      vtu_piece.cell_data
        = {bar_array<std::uint8_t>("state",
                                   ValueType::uint8,
                                   [](const BarValues &v) { return v.state; }),
           bar_array<float>("damage",
                            ValueType::float32,
                            [](const BarValues &v) { return v.damage; }),
           bar_array<float>("strain",
                            ValueType::float32,
                            [](const BarValues &v) { return v.strain; }),
           bar_array<float>("force",
                            ValueType::float32,
                            [](const BarValues &v) { return v.force; }),
           {"bar_kind", ValueType::uint8, 1, lattice.bar_kind.data(), n_bars}};
      vtu_piece.field_data
        = {{"TimeValue", ValueType::float64, 1, &time_value, 1},
           {"step", ValueType::float64, 1, &step_value, 1},
           {"displacement", ValueType::float64, 1, &grip_value, 1},
           {"stress", ValueType::float64, 1, &stress_value, 1}};
    }
  } // namespace output
} // namespace ldemfem
