// Tests of the VTU writer (output/vtu.h): arrays computed by fill functions
// while the file is written give the same file as stored arrays, whatever the
// size of the writer's buffer (one tuple at a time, a remainder in the last
// fill, or everything at once); the cells' offsets are 2, 4, ... and types 3
// across buffer boundaries; LatticeFields' computed arrays hold the
// displacements and strains of the model.
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/output/vtu.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

using namespace ldemfem;
using output::DataArray;
using output::LinePiece;
using output::ValueType;

namespace
{
  std::string
  scratch(const std::string &name)
  {
    const auto dir
      = std::filesystem::temp_directory_path() / "ldemfem_vtu_test";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }

  std::string
  contents(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }

  /// The values of the appended array @p name of the piece of a file written
  /// by write_vtu() (field data, written before the piece, may use the same
  /// names).
  template <typename T>
  std::vector<T>
  appended(const std::string &file, const std::string &name)
  {
    const std::size_t tag
      = file.find("Name=\"" + name + "\"", file.find("<Piece"));
    EXPECT_NE(tag, std::string::npos) << name;
    const std::size_t at     = file.find("offset=\"", tag) + 8;
    const std::size_t offset = std::stoull(file.substr(at));
    const std::size_t base   = file.find('_', file.find("<AppendedData")) + 1;
    std::uint64_t     bytes;
    std::memcpy(&bytes, file.data() + base + offset, sizeof(bytes));
    std::vector<T> values(bytes / sizeof(T));
    std::memcpy(values.data(), file.data() + base + offset + 8, bytes);
    return values;
  }

  /// A piece of @p n_points random points and @p n_cells random lines, with
  /// one point array (3 doubles) and one cell array (float), stored.
  struct RandomPiece
  {
    RandomPiece(const std::size_t n_points, const std::size_t n_cells)
      : points(3 * n_points)
      , lines(2 * n_cells)
      , vectors(3 * n_points)
      , values(n_cells)
    {
      std::mt19937_64                        rng(7);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (double &x : points)
        x = u(rng);
      for (double &x : vectors)
        x = u(rng);
      for (float &x : values)
        x = static_cast<float>(u(rng));
      for (std::uint32_t &l : lines)
        l = static_cast<std::uint32_t>(rng() % n_points);
      piece.points   = points.data();
      piece.n_points = n_points;
      piece.lines    = lines.data();
      piece.n_cells  = n_cells;
    }

    std::vector<double>        points;
    std::vector<std::uint32_t> lines;
    std::vector<double>        vectors;
    std::vector<float>         values;
    double                     time = 1.5;
    LinePiece                  piece;
  };
} // namespace

TEST(WriteVtu, ComputedArraysGiveTheFileOfStoredOnes)
{
  RandomPiece r(1001, 2999);
  LinePiece   stored = r.piece;
  stored.point_data
    = {{"vectors", ValueType::float64, 3, r.vectors.data(), 1001}};
  stored.cell_data = {{"values", ValueType::float32, 1, r.values.data(), 2999}};
  stored.field_data = {{"TimeValue", ValueType::float64, 1, &r.time, 1}};

  LinePiece computed  = stored;
  computed.point_data = {{"vectors",
                          ValueType::float64,
                          3,
                          nullptr,
                          1001,
                          [&](std::size_t first, std::size_t count, void *out)
                          {
                            std::memcpy(out,
                                        r.vectors.data() + 3 * first,
                                        3 * count * sizeof(double));
                          }}};
  computed.cell_data
    = {{"values",
        ValueType::float32,
        1,
        nullptr,
        2999,
        [&](std::size_t first, std::size_t count, void *out)
        { std::memcpy(out, r.values.data() + first, count * sizeof(float)); }}};

  output::write_vtu(scratch("stored.vtu"), stored);
  const std::string reference = contents(scratch("stored.vtu"));
  ASSERT_GT(reference.size(), 2999 * (8 + 4 + 4 + 1));
  // 1 byte: one tuple per fill; 100: remainders; 1 << 20: all at once.
  for (const std::size_t buffer : {std::size_t(1),
                                   std::size_t(100),
                                   std::size_t(1000),
                                   std::size_t(1) << 20})
  {
    output::write_vtu(scratch("computed.vtu"), computed, buffer);
    EXPECT_TRUE(contents(scratch("computed.vtu")) == reference)
      << "buffer of " << buffer << " bytes";
  }

  const auto offsets = appended<std::int32_t>(reference, "offsets");
  const auto types   = appended<std::uint8_t>(reference, "types");
  ASSERT_EQ(offsets.size(), 2999u);
  ASSERT_EQ(types.size(), 2999u);
  for (std::size_t c = 0; c < offsets.size(); ++c)
  {
    ASSERT_EQ(offsets[c], std::int32_t(2 * (c + 1))) << "cell " << c;
    ASSERT_EQ(types[c], 3) << "cell " << c;
  }
  EXPECT_EQ(appended<float>(reference, "values"), r.values);
  EXPECT_EQ(appended<double>(reference, "vectors"), r.vectors);
}

TEST(WriteVtu, AnArrayWithoutDataOrFillIsRefused)
{
  RandomPiece r(10, 20);
  r.piece.cell_data = {{"values", ValueType::float32, 1, nullptr, 20}};
  EXPECT_THROW(output::write_vtu(scratch("refused.vtu"), r.piece),
               std::logic_error);
}

TEST(LatticeFields, ComputedWhileWrittenInAnyPieces)
{
  const lattice::Lattice                 lat({12, 9, 1, 0.005}, 0.25, 2700);
  const std::vector<double>              eps_p(lat.n_bars(), 1e-4);
  const std::vector<double>              eps_r(lat.n_bars(), 3e-4);
  time_integration::LatticeDynamics      dyn(lat, 75e9, eps_p, eps_r);
  std::mt19937_64                        rng(3);
  std::uniform_real_distribution<double> u(-2e-6, 2e-6);
  for (double &x : dyn.position)
    x += u(rng);
  for (std::size_t b = 0; b < lat.n_bars(); b += 7)
    dyn.bar_states().set_kappa(b, 2e-4); // damaged

  const output::LatticeFields fields(dyn, 0.25, 100, 1e-6, 2e6);
  output::write_vtu(scratch("fields.vtu"), fields.piece());
  const std::string reference = contents(scratch("fields.vtu"));
  for (const std::size_t buffer : {std::size_t(1), std::size_t(77)})
  {
    output::write_vtu(scratch("fields-pieces.vtu"), fields.piece(), buffer);
    EXPECT_TRUE(contents(scratch("fields-pieces.vtu")) == reference)
      << "buffer of " << buffer << " bytes";
  }

  const auto displacement = appended<double>(reference, "displacement");
  ASSERT_EQ(displacement.size(), 3 * lat.n_nodes());
  for (std::size_t i = 0; i < displacement.size(); ++i)
    ASSERT_EQ(displacement[i], dyn.position[i] - lat.reference_position[i]);
  const auto strain = appended<float>(reference, "strain");
  const auto state  = appended<std::uint8_t>(reference, "state");
  ASSERT_EQ(strain.size(), lat.n_bars());
  ASSERT_EQ(state.size(), lat.n_bars());
  for (std::size_t b = 0; b < lat.n_bars(); ++b)
  {
    const std::size_t a = 3 * lat.bar_nodes[2 * b],
                      c = 3 * lat.bar_nodes[2 * b + 1];
    double l2           = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
      l2 += std::pow(dyn.position[c + d] - dyn.position[a + d], 2);
    const double l0 = lat.rest_length(b);
    ASSERT_EQ(strain[b], static_cast<float>((std::sqrt(l2) - l0) / l0))
      << "bar " << b;
    ASSERT_EQ(state[b], b % 7 == 0 ? 1 : 0) << "bar " << b;
  }
}
