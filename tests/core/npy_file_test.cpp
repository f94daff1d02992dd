// .npy arrays: the header as NumPy lays it out, slices written from many threads out of order,
// the temporary-and-rename guarantees, shape limits, and numpy itself reading every file.
#include "core_cpu/npy_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "tests/core/error_support.h"
#include "tests/core/npy_test_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;
using test::namesIn;
using Shape = std::vector<std::uint64_t>;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(NpyHeader, IsLaidOutAsNumpyWritesIt) {
  const std::string header = npyHeader(NpyDtype::kFloat32, Shape{3, 4});
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }";
  EXPECT_EQ(header.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ(static_cast<unsigned char>(header[8]) | static_cast<unsigned char>(header[9]) << 8,
            static_cast<int>(header.size() - 10));
  EXPECT_EQ(header.substr(10, dict.size()), dict);
  EXPECT_EQ(header.find_first_not_of(' ', 10 + dict.size()), header.size() - 1);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.size() % 64, 0u);  // the values start aligned, as NumPy's own files
  EXPECT_NE(npyHeader(NpyDtype::kUint8, Shape{5}).find("'descr': '|u1'"), std::string::npos);
  EXPECT_NE(npyHeader(NpyDtype::kInt64, Shape{5}).find("'shape': (5,), }"), std::string::npos);
  EXPECT_NE(npyHeader(NpyDtype::kFloat64, Shape{}).find("'shape': (), }"), std::string::npos);
}

TEST(NpyHeader, ParsesWhatItWrites) {
  const std::vector<Shape> shapes{{}, {0}, {5}, {3, 4}, {2, 3, 4, 5}, Shape(32, 1), {1ull << 40}};
  for (int d = 0; d <= static_cast<int>(NpyDtype::kFloat64); ++d) {
    const auto dtype = static_cast<NpyDtype>(d);
    for (const Shape& shape : shapes) {
      const std::string header = npyHeader(dtype, shape);
      const NpyHeader parsed = parseNpyHeader(header, "a.npy");
      EXPECT_EQ(parsed.dtype, dtype) << header;
      EXPECT_EQ(parsed.shape, shape) << header;
      EXPECT_EQ(parsed.dataOffset, header.size()) << header;
      EXPECT_LT(header.size(), 1024u);
    }
  }
}

TEST(NpyHeader, OtherHeadersAreRefusedNamingTheFile) {
  const std::string good = npyHeader(NpyDtype::kFloat32, Shape{3, 4});
  auto errorFor = [](std::string bytes) {
    return test::inputErrorOf([&] { parseNpyHeader(bytes, "x.npy"); });
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string bytes = good;
    return bytes.replace(bytes.find(from), from.size(), to);
  };
  EXPECT_EQ(errorFor("PK\x03\x04"), "x.npy: bad .npy header: expected \"\x93NUMPY\"");
  EXPECT_EQ(errorFor(replaced(std::string("\x01\x00", 2), std::string("\x02\x00", 2))),
            "x.npy: bad .npy header: expected format version 1.0, not 2.0");
  EXPECT_EQ(errorFor(replaced("<f4", ">f4")),
            "x.npy: bad .npy header: expected a little-endian dtype, not '>f4'");
  EXPECT_EQ(errorFor(replaced("False", "True ")),
            "x.npy: bad .npy header: expected \", 'fortran_order': False, 'shape': \"");
  EXPECT_EQ(errorFor(replaced("(3, 4)", "(3; 4)")),
            "x.npy: bad .npy header: expected ', ' or ')' in the shape");
  EXPECT_EQ(errorFor(good.substr(0, 40)), "x.npy: bad .npy header: expected 118 bytes of header");
  EXPECT_EQ(errorFor(replaced("\n", " ")),
            "x.npy: bad .npy header: expected spaces and a newline after the dictionary");
}

TEST(NpyShape, LimitsAreCheckedBeforeAnythingIsCreated) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/big.npy";
  EXPECT_EQ(npyElementCount(Shape{kMaxNpyDataBytes / 4}, NpyDtype::kFloat32, path),
            kMaxNpyDataBytes / 4);
  EXPECT_EQ(npyElementCount(Shape{0, kMaxNpyDataBytes / 4}, NpyDtype::kFloat32, path), 0u);
  EXPECT_EQ(npyElementCount(Shape{}, NpyDtype::kFloat32, path), 1u);
  const std::string tooMany =
      "an array of shape (4398046511104, 2) and dtype <f4 would hold more "
      "than 17592186044416 bytes";
  EXPECT_EQ(test::inputErrorOf([&] {
              NpyFileWriter(path, NpyDtype::kFloat32, {1ull << 42, 2});
            }),
            path + ": " + tooMany);
  EXPECT_NE(test::inputErrorOf([&] {
              NpyFileWriter(path, NpyDtype::kUint8, {1ull << 40, 1ull << 40});
            }).find("would hold more than 17592186044416 bytes"),
            std::string::npos);  // the product would overflow 64 bits
  EXPECT_EQ(test::inputErrorOf([&] { NpyFileWriter(path, NpyDtype::kUint8, Shape(33, 1)); }),
            path + ": an array of 33 dimensions; at most 32");
  EXPECT_TRUE(namesIn(dir).empty());
}

template <class T>
std::vector<T> valuesOf(const std::string& path) {
  const NpyHeader header = readNpyHeader(path);
  const std::string bytes = readFile(path).substr(header.dataOffset);
  std::vector<T> values(bytes.size() / sizeof(T));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
  return values;
}

TEST(NpyWriter, SlicesFromManyThreadsLandInPlace) {
  const std::string dir = test::tempDir();
  test::writeArray<std::int32_t>(dir + "/a.npy", {64, 100});
  const NpyHeader header = readNpyHeader(dir + "/a.npy");
  EXPECT_EQ(header.dtype, NpyDtype::kInt32);
  EXPECT_EQ(header.shape, (Shape{64, 100}));
  const std::vector<std::int32_t> values = valuesOf<std::int32_t>(dir + "/a.npy");
  ASSERT_EQ(values.size(), 6400u);
  for (std::uint64_t i = 0; i < values.size(); ++i)
    ASSERT_EQ(values[i], test::valueAt<std::int32_t>(i));
  EXPECT_EQ(namesIn(dir), std::vector<std::string>{"a.npy"});  // no temporary left
}

TEST(NpyWriter, NothingAppearsBeforeCommitAndAnUncommittedWriterLeavesNothing) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/a.npy";
  {
    std::ofstream(path) << "old";
    NpyFileWriter writer(path, NpyDtype::kFloat32, {10, 3});
    const std::vector<float> row{1, 2, 3};
    writer.write<float>(27, row);
    ASSERT_EQ(namesIn(dir).size(), 2u);
    const std::string temporary = dir + "/" + namesIn(dir)[0];
    EXPECT_TRUE(temporary.starts_with(dir + "/.a.npy.tmp-")) << temporary;
    EXPECT_EQ(fs::file_size(temporary), 128u + 30 * 4);  // its full size from the start
    EXPECT_EQ(readFile(path), "old");
  }
  EXPECT_EQ(namesIn(dir), std::vector<std::string>{"a.npy"});
  EXPECT_EQ(readFile(path), "old");
  NpyFileWriter writer(path, NpyDtype::kFloat32, {10, 3});
  writer.commit();  // unwritten values are zero
  EXPECT_EQ(valuesOf<float>(path), std::vector<float>(30, 0.0f));
}

TEST(NpyWriter, MisuseIsRefused) {
  const std::string dir = test::tempDir();
  NpyFileWriter writer(dir + "/a.npy", NpyDtype::kFloat32, {4});
  const std::vector<float> two{1, 2};
  const std::vector<double> wrong{1};
  EXPECT_THROW(writer.write<double>(0, wrong), std::logic_error);
  EXPECT_THROW(writer.write<float>(3, two), std::logic_error);
  EXPECT_THROW(writer.write<float>(5, std::span<const float>()), std::logic_error);
  writer.write<float>(2, two);
  NpyFileWriter moved(std::move(writer));
  EXPECT_THROW(writer.commit(), std::logic_error);  // the moved-from writer holds nothing
  moved.commit();
  EXPECT_THROW(moved.write<float>(0, two), std::logic_error);
  EXPECT_THROW(moved.commit(), std::logic_error);
  EXPECT_EQ(valuesOf<float>(dir + "/a.npy"), (std::vector<float>{0, 0, 1, 2}));
}

TEST(NpyWriter, IoFailuresNameThePathAndTheStep) {
  const std::string path = test::tempDir() + "/missing/a.npy";
  try {
    NpyFileWriter writer(path, NpyDtype::kFloat32, {4});
    ADD_FAILURE() << "created a file in a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with(path + ": cannot create temporary file"))
        << e.what();
  }
}

}  // namespace
}  // namespace facemote
