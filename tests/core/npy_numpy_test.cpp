// numpy itself reads what NpyFileWriter writes (numpy.load, also with mmap_mode="r": dtypes,
// shapes, C order, values), and our header reader reads what numpy.save writes. numpy missing is
// a failure, not a skip: scripts/setup.sh installs python3-numpy.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "core_cpu/npy_file.h"
#include "tests/core/npy_test_support.h"
#include "tests/core/python_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

using Shape = std::vector<std::uint64_t>;

// Each argument is "PATH;DESCR;SHAPE" (SHAPE comma-separated, empty for a scalar): the file must
// load with that dtype and shape, as a memory map, and hold the values of npy_test_support.h.
// With "save DIR" it writes files with numpy.save instead.
constexpr const char* kCheckScript = R"py(
import sys
try:
    import numpy as np
except ImportError:
    sys.exit(sys.executable + " has no numpy: install python3-numpy (scripts/setup.sh)")

def values(kind, n):
    i = np.arange(n, dtype=np.int64)
    return {"b1": i % 3 == 0, "i1": i % 256 - 128, "u1": i % 251, "i2": i * 3 - 30000,
            "u2": i % 65521, "i4": i * 7 - 1000, "u4": i * 65537, "i8": i * 2**33 - 5,
            "u8": i.astype(np.uint64) << np.uint64(40), "f4": (i % 1000) * 0.125 - 50,
            "f8": i * 0.5 - 1e9}[kind]

if sys.argv[1] == "save":
    np.save(sys.argv[2] + "/f4.npy", np.zeros((3, 4), dtype="<f4"))
    np.save(sys.argv[2] + "/i8.npy", np.arange(5, dtype="<i8"))
    np.save(sys.argv[2] + "/u1.npy", np.zeros((2, 3, 4), dtype="|u1"))
    np.save(sys.argv[2] + "/f8.npy", np.float64(2.5))
    np.save(sys.argv[2] + "/b1.npy", np.zeros((0,), dtype="|b1"))
    sys.exit(0)
failed = 0
for arg in sys.argv[1:]:
    path, descr, shape = arg.split(";")
    shape = tuple(int(x) for x in shape.split(",") if x)
    with open(path, "rb") as f:
        version = np.lib.format.read_magic(f)
        np.lib.format.read_array_header_1_0(f)
        aligned = f.tell() % 64 == 0
    a = np.load(path, mmap_mode="r")
    want = values(descr[1:], int(np.prod(shape, dtype=np.int64))).astype(descr).reshape(shape)
    checks = {"version 1.0": version == (1, 0), "64-byte aligned": aligned,
              "a memory map": isinstance(a, np.memmap) or a.size == 0,
              "dtype " + descr: a.dtype.str == descr, "shape " + str(shape): a.shape == shape,
              "C order": a.flags["C_CONTIGUOUS"], "values": np.array_equal(a, want)}
    for what, ok in checks.items():
        if not ok:
            print(path + ": not " + what)
            failed += 1
sys.exit(1 if failed else 0)
)py";

struct ArrayCase {
  const char* name;
  NpyDtype dtype;
  Shape shape;
  std::function<void(const std::string&, const Shape&)> write;
};

std::vector<ArrayCase> arrayCases() {
  using namespace test;
  return {
      {"f4_3d", NpyDtype::kFloat32, {3, 4, 5}, writeArray<float>},
      {"f4_frames", NpyDtype::kFloat32, {1000, 68}, writeArray<float>},
      {"f4_empty", NpyDtype::kFloat32, {0, 68}, writeArray<float>},
      {"f8_scalar", NpyDtype::kFloat64, {}, writeArray<double>},
      {"b1", NpyDtype::kBool, {4, 25}, writeArray<bool>},
      {"i1", NpyDtype::kInt8, {300}, writeArray<std::int8_t>},
      {"u1", NpyDtype::kUint8, {7, 11}, writeArray<std::uint8_t>},
      {"i2", NpyDtype::kInt16, {5, 5, 5}, writeArray<std::int16_t>},
      {"u2", NpyDtype::kUint16, {70000}, writeArray<std::uint16_t>},
      {"i4", NpyDtype::kInt32, {1000}, writeArray<std::int32_t>},
      {"u4", NpyDtype::kUint32, {100, 2}, writeArray<std::uint32_t>},
      {"i8", NpyDtype::kInt64, {2, 3}, writeArray<std::int64_t>},
      {"u8", NpyDtype::kUint64, {9}, writeArray<std::uint64_t>},
  };
}

std::string writeScript(const std::string& dir) {
  const std::string path = dir + "/check_npy.py";
  std::ofstream(path) << kCheckScript;
  return path;
}

TEST(NpyNumpy, NumpyLoadsEveryDtypeAsAMemoryMap) {
  const std::string dir = test::tempDir();
  std::string command = test::python3() + " " + writeScript(dir);
  for (const ArrayCase& c : arrayCases()) {
    const std::string path = dir + "/" + c.name + ".npy";
    c.write(path, c.shape);
    std::string shape;
    for (std::size_t i = 0; i < c.shape.size(); ++i)
      shape += (i ? "," : "") + std::to_string(c.shape[i]);
    command += " '" + path + ";" + std::string(npyDescr(c.dtype)) + ";" + shape + "'";
  }
  const test::CommandResult result = test::runCommand(command);
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(result.output, "");
}

TEST(NpyNumpy, HeadersNumpyWritesAreRead) {
  const std::string dir = test::tempDir();
  const test::CommandResult result =
      test::runCommand(test::python3() + " " + writeScript(dir) + " save " + dir);
  ASSERT_EQ(result.status, 0) << result.output;
  const std::vector<std::tuple<const char*, NpyDtype, Shape>> expected{
      {"f4", NpyDtype::kFloat32, {3, 4}},  {"i8", NpyDtype::kInt64, {5}},
      {"u1", NpyDtype::kUint8, {2, 3, 4}}, {"f8", NpyDtype::kFloat64, {}},
      {"b1", NpyDtype::kBool, {0}},
  };
  for (const auto& [name, dtype, shape] : expected) {
    const NpyHeader header = readNpyHeader(dir + "/" + name + ".npy");
    EXPECT_EQ(header.dtype, dtype) << name;
    EXPECT_EQ(header.shape, shape) << name;
    EXPECT_EQ(header.dataOffset % 64, 0u) << name;
  }
}

}  // namespace
}  // namespace facemote
