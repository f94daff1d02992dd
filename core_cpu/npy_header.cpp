// The .npy header of npy_file.h: dtypes, shape checks, writing and reading the version 1.0 header.
#include <algorithm>
#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core_cpu/error.h"
#include "core_cpu/npy_file.h"

namespace facemote {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";
constexpr std::size_t kPreambleSize = 10;  // magic, version (2 bytes), header length (2 bytes)
constexpr std::size_t kAlignment = 64;     // where NumPy starts the values

struct DtypeInfo {
  NpyDtype dtype;
  std::string_view descr;
  std::size_t size;
};
constexpr std::array<DtypeInfo, 11> kDtypes{{
    {NpyDtype::kBool, "|b1", 1},
    {NpyDtype::kInt8, "|i1", 1},
    {NpyDtype::kUint8, "|u1", 1},
    {NpyDtype::kInt16, "<i2", 2},
    {NpyDtype::kUint16, "<u2", 2},
    {NpyDtype::kInt32, "<i4", 4},
    {NpyDtype::kUint32, "<u4", 4},
    {NpyDtype::kInt64, "<i8", 8},
    {NpyDtype::kUint64, "<u8", 8},
    {NpyDtype::kFloat32, "<f4", 4},
    {NpyDtype::kFloat64, "<f8", 8},
}};

const DtypeInfo& info(NpyDtype dtype) {
  return kDtypes.at(static_cast<std::size_t>(dtype));
}

// "(3, 4)", "(5,)" or "()", as Python writes a tuple.
std::string shapeText(std::span<const std::uint64_t> shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + (shape.size() == 1 ? ",)" : ")");
}

// A cursor over the header's dictionary; each step throws naming the file and what it expected.
struct HeaderReader {
  std::string_view rest;
  const std::string& path;

  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(path, 0, "bad .npy header: expected " + expected);
  }
  void expect(std::string_view text) {
    if (rest.substr(0, text.size()) != text) fail("\"" + std::string(text) + "\"");
    rest.remove_prefix(text.size());
  }
  std::string_view until(char end) {
    const std::size_t at = rest.find(end);
    if (at == std::string_view::npos) fail(std::string("'") + end + "'");
    const std::string_view text = rest.substr(0, at);
    rest.remove_prefix(at + 1);
    return text;
  }
  std::uint64_t number() {
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
    if (ec != std::errc()) fail("a dimension");
    rest.remove_prefix(static_cast<std::size_t>(end - rest.data()));
    return value;
  }
};

std::vector<std::uint64_t> readShape(HeaderReader& reader) {
  std::vector<std::uint64_t> shape;
  reader.expect("(");
  while (!reader.rest.starts_with(")")) {
    shape.push_back(reader.number());
    if (reader.rest.starts_with(", "))
      reader.expect(", ");
    else if (reader.rest.starts_with(",)") && shape.size() == 1)
      reader.expect(",");
    else if (!reader.rest.starts_with(")"))
      reader.fail("', ' or ')' in the shape");
  }
  reader.expect(")");
  return shape;
}

}  // namespace

std::string_view npyDescr(NpyDtype dtype) {
  return info(dtype).descr;
}

std::size_t npyItemSize(NpyDtype dtype) {
  return info(dtype).size;
}

std::uint64_t npyElementCount(std::span<const std::uint64_t> shape, NpyDtype dtype,
                              const std::string& path) {
  if (shape.size() > kMaxNpyDims) {
    throw InputError(path, 0,
                     "an array of " + std::to_string(shape.size()) + " dimensions; at most " +
                         std::to_string(kMaxNpyDims));
  }
  const std::uint64_t limit = kMaxNpyDataBytes / npyItemSize(dtype);
  std::uint64_t count = 1;
  for (const std::uint64_t dim : shape) {
    if (dim > limit || (dim != 0 && count > limit / dim)) {
      throw InputError(path, 0,
                       "an array of shape " + shapeText(shape) + " and dtype " +
                           std::string(npyDescr(dtype)) + " would hold more than " +
                           std::to_string(kMaxNpyDataBytes) + " bytes");
    }
    count *= dim;
  }
  return count;
}

std::string npyHeader(NpyDtype dtype, std::span<const std::uint64_t> shape) {
  std::string dict = "{'descr': '" + std::string(npyDescr(dtype)) +
                     "', 'fortran_order': False, 'shape': " + shapeText(shape) + ", }";
  const std::size_t unpadded = kPreambleSize + dict.size() + 1;  // + the newline
  dict.append((kAlignment - unpadded % kAlignment) % kAlignment, ' ');
  dict += '\n';
  std::string header(kMagic);
  header += '\x01';  // version 1.0
  header += '\x00';
  header += static_cast<char>(dict.size() & 0xFF);  // little-endian uint16
  header += static_cast<char>(dict.size() >> 8);
  return header + dict;
}

NpyHeader parseNpyHeader(std::string_view bytes, const std::string& path) {
  HeaderReader reader{bytes, path};
  reader.expect(kMagic);
  if (reader.rest.size() < 4) reader.fail("a version and a header length");
  if (reader.rest[0] != 1 || reader.rest[1] != 0) {
    reader.fail("format version 1.0, not " +
                std::to_string(static_cast<unsigned char>(reader.rest[0])) + "." +
                std::to_string(static_cast<unsigned char>(reader.rest[1])));
  }
  reader.rest.remove_prefix(2);
  const std::size_t length = static_cast<unsigned char>(reader.rest[0]) |
                             static_cast<std::size_t>(static_cast<unsigned char>(reader.rest[1]))
                                 << 8;
  if (reader.rest.size() < 2 + length) reader.fail(std::to_string(length) + " bytes of header");
  reader.rest = reader.rest.substr(2, length);
  reader.expect("{'descr': '");
  const std::string_view descr = reader.until('\'');
  const auto known = std::find_if(kDtypes.begin(), kDtypes.end(),
                                  [&](const DtypeInfo& d) { return d.descr == descr; });
  if (known == kDtypes.end())
    reader.fail("a little-endian dtype, not '" + std::string(descr) + "'");
  reader.expect(", 'fortran_order': False, 'shape': ");
  NpyHeader header{known->dtype, readShape(reader), kPreambleSize + length};
  reader.expect(", }");
  if (reader.rest.find_first_not_of(' ') != reader.rest.size() - 1 ||
      !reader.rest.ends_with('\n')) {
    reader.fail("spaces and a newline after the dictionary");
  }
  return header;
}

NpyHeader readNpyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open");
  std::string bytes(kPreambleSize + 0xFFFF, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  NpyHeader header = parseNpyHeader(bytes, path);
  const std::uint64_t data =
      npyElementCount(header.shape, header.dtype, path) * npyItemSize(header.dtype);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size != header.dataOffset + data) {
    throw InputError(path, 0,
                     "expected " + std::to_string(header.dataOffset + data) +
                         " bytes for its header and values, found " +
                         (ec ? ec.message() : std::to_string(size)));
  }
  return header;
}

}  // namespace facemote
