#pragma once
// NumPy .npy arrays (format version 1.0, docs/datasets.md) that numpy.load reads, also with
// mmap_mode="r": little-endian dtypes, C order, the shape known before any value. NpyFileWriter
// lays a file out at its full size and takes slices from any thread, in any order.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace facemote {

static_assert(std::endian::native == std::endian::little, "values are written in host order");

enum class NpyDtype {
  kBool,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64
};

// NumPy's descr string: "|b1", "|i1", "|u1", "<i2", "<u2", "<i4", "<u4", "<i8", "<u8", "<f4",
// "<f8" (one-byte types have no byte order, as numpy writes them).
std::string_view npyDescr(NpyDtype dtype);
// Bytes per element.
std::size_t npyItemSize(NpyDtype dtype);

// The dtype of a C++ element type; a type with none does not compile.
template <class T>
constexpr NpyDtype npyDtypeOf() {
  if constexpr (std::is_same_v<T, bool>)
    return NpyDtype::kBool;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return NpyDtype::kInt8;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return NpyDtype::kUint8;
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return NpyDtype::kInt16;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return NpyDtype::kUint16;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return NpyDtype::kInt32;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return NpyDtype::kUint32;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return NpyDtype::kInt64;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return NpyDtype::kUint64;
  else if constexpr (std::is_same_v<T, float>)
    return NpyDtype::kFloat32;
  else if constexpr (std::is_same_v<T, double>)
    return NpyDtype::kFloat64;
  else
    static_assert(sizeof(T) == 0, "no NumPy dtype for this type");
}

// At most this many dimensions (NumPy 1.x's limit), and this many bytes of values in one array:
// 16 TiB, the largest file ext4 holds with 4 KiB blocks. So a header is always under 1 KiB and
// version 1.0 (up to 64 KiB of header) always suffices.
inline constexpr std::size_t kMaxNpyDims = 32;
inline constexpr std::uint64_t kMaxNpyDataBytes = std::uint64_t{1} << 44;

// The number of elements of `shape`. Throws InputError naming `path` when there are more than
// kMaxNpyDims dimensions or the values would need more than kMaxNpyDataBytes.
std::uint64_t npyElementCount(std::span<const std::uint64_t> shape, NpyDtype dtype,
                              const std::string& path);

// The whole header: "\x93NUMPY", version 1.0, its length, and the dictionary
// "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }" padded with spaces and a final
// newline so that the values start at a multiple of 64 bytes, as NumPy writes it.
std::string npyHeader(NpyDtype dtype, std::span<const std::uint64_t> shape);

struct NpyHeader {
  NpyDtype dtype = NpyDtype::kUint8;
  std::vector<std::uint64_t> shape;
  std::uint64_t dataOffset = 0;  // where the values start
};
// Reads a version 1.0 header with the keys in NumPy's order (as npyHeader and numpy.save write
// them), C order only. Throws InputError naming `path` and what was expected.
NpyHeader parseNpyHeader(std::string_view bytes, const std::string& path);
// Reads the header of the file at `path` and checks that the file holds exactly its values.
NpyHeader readNpyHeader(const std::string& path);

// Gives the open file `fd` its full `size`: blocks reserved with fallocate where the file system
// can (a full disk fails here, not hours into a run), else a sparse file; both read as zeros.
// Returns 0 or the errno.
int reserveFileSize(int fd, std::uint64_t size);

// One .npy file being written. The constructor creates a temporary beside `path`
// (".NAME.tmp-PID-N") at its full size, header written and values zero (space reserved where the
// file system can); write() fills slices; commit() makes it durable and renames it over `path`. A
// writer destroyed uncommitted removes its temporary, so `path` is never half-written. Move-only.
class NpyFileWriter {
 public:
  // Throws InputError (npyElementCount) for a shape out of bounds, std::runtime_error naming the
  // path and the step for an I/O failure (disk full included).
  NpyFileWriter(std::string path, NpyDtype dtype, std::vector<std::uint64_t> shape);
  ~NpyFileWriter();
  NpyFileWriter(NpyFileWriter&& other) noexcept;
  NpyFileWriter& operator=(NpyFileWriter&&) = delete;
  NpyFileWriter(const NpyFileWriter&) = delete;
  NpyFileWriter& operator=(const NpyFileWriter&) = delete;

  // Writes `values` at element `offset` (in C order) with pwrite. Safe from many threads at once
  // for disjoint slices, not during commit(). Throws std::logic_error when T is not the dtype, the
  // slice runs past the end or the file is committed; std::runtime_error for an I/O failure.
  template <class T>
  void write(std::uint64_t offset, std::span<const T> values) {
    writeElements(npyDtypeOf<T>(), offset, values.data(), values.size());
  }
  // fsync, rename over `path`, fsync of the directory; then the writer is done. Throws
  // std::runtime_error naming the step (the temporary is removed then).
  void commit();

  const std::string& path() const { return path_; }
  NpyDtype dtype() const { return dtype_; }
  const std::vector<std::uint64_t>& shape() const { return shape_; }
  std::uint64_t elementCount() const { return elements_; }

 private:
  void writeElements(NpyDtype type, std::uint64_t offset, const void* data, std::uint64_t count);
  void removeTemporary() noexcept;

  std::string path_;
  std::string temporary_;
  NpyDtype dtype_;
  std::vector<std::uint64_t> shape_;
  std::uint64_t elements_ = 0;
  std::uint64_t dataOffset_ = 0;
  int fd_ = -1;  // -1 once committed, removed or moved from
};

}  // namespace facemote
