#ifndef ldemfem_output_vtu_h
#define ldemfem_output_vtu_h

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

/**
 * @file
 * VTK XML unstructured grids (.vtu) with raw binary appended data and the
 * time record (.pvd) that ParaView opens as one time series. Plain C++: the FE
 * far field writes its own pieces (deal.II DataOut) and lists them in the same
 * TimeRecord as another part.
 */

namespace ldemfem
{
  namespace time_integration
  {
    class LatticeDynamics;
  }

  namespace output
  {
    /// The element type of a DataArray, with its VTK name.
    enum class ValueType
    {
      uint8,
      int32,
      float32,
      float64
    };

    /**
     * Writes the tuples [@p first, @p first + @p count) of an array to
     * @p out: count x n_components values of the array's type.
     */
    using TupleFill = std::function<
      void(const std::size_t first, const std::size_t count, void *out)>;

    /**
     * One named array of a piece: @p n_tuples tuples of @p n_components
     * values of @p type, either stored at @p data (not owned; it must live
     * until the piece is written) or, if @p data is null, computed by
     * @p fill a few thousand tuples at a time while the file is written, so
     * that no whole array is held in memory.
     */
    struct DataArray
    {
      std::string  name;
      ValueType    type         = ValueType::float64;
      unsigned int n_components = 1;
      const void  *data         = nullptr;
      std::size_t  n_tuples     = 0;
      TupleFill    fill         = nullptr;
    };

    /**
     * A piece of an unstructured grid whose cells are all VTK_LINE (type 3):
     * points (3 coordinates each, Float64) and cells given by their two point
     * indices (Int32), with point, cell and field data.
     */
    struct LinePiece
    {
      const double          *points   = nullptr;
      std::size_t            n_points = 0;
      const std::uint32_t   *lines    = nullptr;
      std::size_t            n_cells  = 0;
      std::vector<DataArray> point_data;
      std::vector<DataArray> cell_data;
      /// Arrays of the whole data set (e.g. TimeValue), one tuple each.
      std::vector<DataArray> field_data;
    };

    /// The default size of write_vtu()'s buffer for computed arrays [bytes].
    constexpr std::size_t write_vtu_buffer_bytes = 1 << 20;

    /**
     * Write @p piece to @p path as a VTK XML UnstructuredGrid, version 1.0,
     * header type UInt64, raw binary appended data in the byte order of this
     * machine; atomically (temporary file, then rename). Arrays given by a
     * fill function, and the cells' offsets and types, are written through a
     * buffer of about @p buffer_bytes (at least one tuple), so the memory a
     * write needs does not grow with the piece; the file does not depend on
     * @p buffer_bytes. Requires fewer than 2^31 points.
     */
    void write_vtu(const std::string &path,
                   const LinePiece   &piece,
                   const std::size_t  buffer_bytes = write_vtu_buffer_bytes);

    /**
     * A ParaView time record (.pvd): a list of data sets, each with its time
     * and part (0: the lattice; further parts, e.g. the FE far field, beside
     * it at the same times).
     */
    class TimeRecord
    {
    public:
      /// One data set of the record.
      struct Entry
      {
        double       time;
        unsigned int part;
        std::string  file;
      };

      /// Add @p file (relative to the record) at @p time [s] as @p part.
      void add(const double       time,
               const std::string &file,
               const unsigned int part = 0);

      /// Write the record to @p path, atomically.
      void write(const std::string &path) const;

      /// The entries so far.
      const std::vector<Entry> &
      entries() const
      {
        return list;
      }

      /// Forget all entries (e.g. before they are read back from a
      /// checkpoint).
      void
      clear()
      {
        list.clear();
      }

    private:
      std::vector<Entry> list;
    };

    /**
     * The fields of a lattice for ParaView: every node as a point at its
     * reference position, every bar (platen links included) as a line cell.
     *
     * Point data: `displacement` (Float64, 3) [m], `node_kind` (UInt8:
     * 0 corner, 1 centre, 2 platen).
     * Cell data: `state` (UInt8: 0 undamaged, 1 damaged, 2 broken, from
     * constitutive::bar_state()), `damage` \f$D = 1 - f(\kappa)\f$ with f the
     * tensile secant factor of constitutive::secant_factor() at the largest
     * strain seen (Float32, [-]; a bar in compression still has its full
     * stiffness), `strain` \f$(l - l_0)/l_0\f$ (Float32, [-]), `force` the
     * axial force, tension positive (Float32, [N]), `bar_kind` (UInt8:
     * lattice::BarKind).
     * Field data: `TimeValue` [s], `step`, `displacement` of the pulled grip
     * [m] and `stress` [Pa].
     *
     * Nothing of the size of the model is stored: the piece's point and cell
     * arrays are computed from @p dynamics while write_vtu() writes them
     * (for the 700x700x1 model the arrays held at once would be 160 MB), so
     * @p dynamics must not change before the piece is written. Neither
     * copyable nor movable: the piece refers to this object.
     */
    class LatticeFields
    {
    public:
      /// The fields of @p dynamics, evaluated when the piece is written.
      LatticeFields(const time_integration::LatticeDynamics &dynamics,
                    const double                             time,
                    const std::size_t                        step,
                    const double                             grip_displacement,
                    const double                             stress);

      LatticeFields(const LatticeFields &)            = delete;
      LatticeFields &operator=(const LatticeFields &) = delete;

      /// The piece that write_vtu() writes (refers to this object and to
      /// the dynamics).
      const LinePiece &
      piece() const
      {
        return vtu_piece;
      }

    private:
      /// The cell values of bar @p b.
      struct BarValues
      {
        std::uint8_t state;
        float        damage, strain, force;
      };
      BarValues bar_values(const std::size_t b) const;

      /// A cell array of the value @p get picks from bar_values().
      template <typename T, typename Get>
      DataArray bar_array(const char *name, const ValueType type, Get get);

      const time_integration::LatticeDynamics &dynamics;
      double    time_value, step_value, grip_value, stress_value;
      LinePiece vtu_piece;
    };
  } // namespace output
} // namespace ldemfem

#endif
