/**
 * @file
 * Checkpoint files (output/checkpoint.h): what is written is read back
 * exactly; a flipped byte in the data, a truncated file, another format
 * version and a missing file are refused with CheckpointError naming the
 * file; the listing orders by step and ignores temporary files; the old ones
 * are removed. Borrowed arrays (written without a copy) give the file and
 * checksum of owned ones; arrays read in place land in the caller's vectors
 * (one of another size, or missing, in the reals instead), and a flipped byte
 * in one is refused. Expected values are those written (exact equality).
 */

#include <ldemfem/output/checkpoint.h>

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace
{
  using namespace ldemfem::output;
  namespace fs = std::filesystem;

  std::string
  scratch(const std::string &name)
  {
    const fs::path dir
      = fs::temp_directory_path() / ("ldemfem-checkpoint-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
  }

  Checkpoint
  sample()
  {
    Checkpoint c;
    c.reals["position"]
      = {1.0, -2.5, 1e-300, std::numeric_limits<double>::max()};
    c.reals["empty"] = {};
    c.reals["pattern"].assign(1000, 0.0);
    for (std::size_t i = 0; i < 1000; ++i)
      c.reals["pattern"][i] = 0.1234567890123 * i;
    c.integers["step"]    = {123456789012ull};
    c.texts["identity"]   = "set Density = 2700\nsubsection Material\nend\n";
    c.texts["empty_text"] = "";
    return c;
  }

  std::string
  read_bytes(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  void
  write_bytes(const std::string &path, const std::string &bytes)
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }

  /// Flip bit @p mask of the first byte of the value 0.1234567890123 i of
  /// sample()'s "pattern" in the file @p path.
  void
  flip_pattern_bit(const std::string &path,
                   const std::size_t  i,
                   const unsigned int mask)
  {
    std::string  bytes = read_bytes(path);
    const double value = 0.1234567890123 * i;
    char         bits[sizeof(double)];
    std::memcpy(bits, &value, sizeof(double));
    const auto at = bytes.find(std::string(bits, sizeof(double)));
    ASSERT_NE(at, std::string::npos);
    bytes[at] = static_cast<char>(bytes[at] ^ mask);
    write_bytes(path, bytes);
  }

  /// The message of the CheckpointError that reading @p path (with
  /// @p in_place) throws.
  std::string
  refusal(const std::string                                  &path,
          const std::map<std::string, std::vector<double> *> &in_place = {})
  {
    try
    {
      read_checkpoint(path, in_place);
    }
    catch (const CheckpointError &e)
    {
      return e.what();
    }
    return "";
  }
} // namespace

TEST(Checkpoint, RoundTripIsExact)
{
  const std::string path = scratch("roundtrip") + "/checkpoint-0000000001.h5";
  const Checkpoint  written = sample();
  write_checkpoint(path, written);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Checkpoint read = read_checkpoint(path);
  EXPECT_EQ(read.reals, written.reals);
  EXPECT_EQ(read.integers, written.integers);
  EXPECT_EQ(read.texts, written.texts);
  EXPECT_EQ(checkpoint_checksum(read), checkpoint_checksum(written));
}

TEST(Checkpoint, BorrowedArraysAreWrittenAsOwnedOnes)
{
  const std::string dir   = scratch("borrowed");
  const Checkpoint  owned = sample();
  Checkpoint        lent  = owned;
  const auto        moved = lent.reals.extract("pattern");
  lent.borrowed_reals["pattern"]
    = {moved.mapped().data(), moved.mapped().size()};
  EXPECT_EQ(checkpoint_checksum(lent), checkpoint_checksum(owned));
  write_checkpoint(dir + "/lent.h5", lent);
  const Checkpoint read = read_checkpoint(dir + "/lent.h5");
  EXPECT_EQ(read.reals, owned.reals);
  EXPECT_TRUE(read.borrowed_reals.empty());

  lent.borrowed_reals["position"] = {moved.mapped().data(), 3};
  EXPECT_THROW(checkpoint_checksum(lent), std::logic_error);
}

TEST(Checkpoint, ArraysReadInPlace)
{
  const std::string path    = scratch("in-place") + "/checkpoint-0000000004.h5";
  const Checkpoint  written = sample();
  write_checkpoint(path, written);
  std::vector<double> pattern(1000, -1.0), position(3, -1.0), absent(5, -1.0);
  const Checkpoint    read = read_checkpoint(path,
                                          {{"pattern", &pattern},
                                              {"position", &position},
                                              {"absent", &absent}});
  EXPECT_EQ(pattern, written.reals.at("pattern"));
  EXPECT_EQ(read.reals.count("pattern"), 0u);
  // Another size (4 stored, 3 given): returned in the reals, the vector
  // untouched; missing: an empty entry.
  EXPECT_EQ(read.reals.at("position"), written.reals.at("position"));
  EXPECT_EQ(position, std::vector<double>(3, -1.0));
  EXPECT_TRUE(read.reals.at("absent").empty());
  EXPECT_EQ(absent, std::vector<double>(5, -1.0));
  EXPECT_EQ(read.reals.at("empty"), written.reals.at("empty"));
  EXPECT_EQ(read.texts, written.texts);

  // A flipped byte in an array read in place is refused all the same.
  flip_pattern_bit(path, 321, 0x10);
  const std::string message = refusal(path, {{"pattern", &pattern}});
  EXPECT_NE(message.find("is corrupt"), std::string::npos) << message;
}

TEST(Checkpoint, ChecksumSeesEveryChange)
{
  const Checkpoint    c    = sample();
  const std::uint64_t base = checkpoint_checksum(c);
  Checkpoint          d    = c;
  d.reals["pattern"][500]  = std::nextafter(d.reals["pattern"][500], 1e9);
  EXPECT_NE(checkpoint_checksum(d), base);
  d                      = c;
  d.texts["identity"][4] = 'X';
  EXPECT_NE(checkpoint_checksum(d), base);
  d = c;
  d.integers["step"][0] += 1;
  EXPECT_NE(checkpoint_checksum(d), base);
  d = c;
  d.reals["empty"].push_back(0.0);
  EXPECT_NE(checkpoint_checksum(d), base);
}

TEST(Checkpoint, FlippedByteInTheDataIsRefused)
{
  const std::string path = scratch("flip") + "/checkpoint-0000000002.h5";
  write_checkpoint(path, sample());
  flip_pattern_bit(path, 777, 0x01);
  const std::string message = refusal(path);
  EXPECT_NE(message.find("is corrupt"), std::string::npos) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

TEST(Checkpoint, TruncatedFileIsRefused)
{
  const std::string path = scratch("truncated") + "/checkpoint-0000000003.h5";
  write_checkpoint(path, sample());
  const std::string bytes = read_bytes(path);
  for (const std::size_t keep :
       {std::size_t(0), std::size_t(100), bytes.size() / 2, bytes.size() - 1})
  {
    write_bytes(path, bytes.substr(0, keep));
    const std::string message = refusal(path);
    EXPECT_FALSE(message.empty()) << "kept " << keep << " bytes";
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}

TEST(Checkpoint, OtherFormatVersionIsRefused)
{
  const std::string path = scratch("version") + "/checkpoint-0000000004.h5";
  write_checkpoint(path, sample());
  {
    const hid_t         file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t         attr = H5Aopen(file, "format_version", H5P_DEFAULT);
    const std::uint64_t version = checkpoint_format_version + 1;
    ASSERT_GE(H5Awrite(attr, H5T_NATIVE_UINT64, &version), 0);
    H5Aclose(attr);
    H5Fclose(file);
  }
  const std::string message = refusal(path);
  EXPECT_NE(message.find("format version"), std::string::npos) << message;
}

TEST(Checkpoint, MissingFileIsRefused)
{
  const std::string message = refusal(scratch("missing") + "/none.h5");
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
}

TEST(Checkpoint, ListingAndRemoval)
{
  const std::string dir = scratch("list");
  for (const std::uint64_t step : {30u, 5u, 1000u, 200u})
    write_checkpoint(dir + "/" + checkpoint_file_name(step), sample());
  write_bytes(dir + "/" + checkpoint_file_name(99999) + ".tmp", "half");
  write_bytes(dir + "/checkpoint-notes.txt", "x");
  EXPECT_EQ(checkpoint_file_name(42), "checkpoint-0000000042.h5");
  std::vector<std::string> expected;
  for (const std::uint64_t step : {5u, 30u, 200u, 1000u})
    expected.push_back(dir + "/" + checkpoint_file_name(step));
  EXPECT_EQ(list_checkpoints(dir), expected);
  remove_old_checkpoints(dir, 2);
  EXPECT_EQ(list_checkpoints(dir),
            (std::vector<std::string>{expected[2], expected[3]}));
  EXPECT_TRUE(list_checkpoints(dir + "/nowhere").empty());
}
