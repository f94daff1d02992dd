#pragma once
// Arrays the .npy tests write and check: values defined by their flat index, which the numpy
// check script computes the same way, written the way the dataset writer will write them.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "core_cpu/npy_file.h"

namespace facemote::test {

// The names in directory `dir`, sorted: what a writer left there.
inline std::vector<std::string> namesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The value at flat (C-order) index i; npy_numpy_test.cpp's script has the same formulas.
template <class T>
T valueAt(std::uint64_t i) {
  const auto s = static_cast<std::int64_t>(i);
  if constexpr (std::is_same_v<T, bool>)
    return i % 3 == 0;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return static_cast<T>(s % 256 - 128);
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return static_cast<T>(i % 251);
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return static_cast<T>(s * 3 - 30000);
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return static_cast<T>(i % 65521);
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return static_cast<T>(s * 7 - 1000);
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return static_cast<T>(i * 65537);
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return s * (std::int64_t{1} << 33) - 5;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return i << 40;
  else if constexpr (std::is_same_v<T, float>)
    return static_cast<float>(s % 1000) * 0.125f - 50;
  else
    return static_cast<double>(s) * 0.5 - 1e9;
}

// Writes the array in slices of 37 elements from 4 threads, each going through its slices last
// to first, so they land out of order and interleaved.
template <class T>
void writeArray(const std::string& path, const std::vector<std::uint64_t>& shape) {
  NpyFileWriter writer(path, npyDtypeOf<T>(), shape);
  const std::uint64_t n = writer.elementCount();
  const auto values = std::make_unique<T[]>(n);  // not std::vector, whose bool has no data()
  for (std::uint64_t i = 0; i < n; ++i) values[i] = valueAt<T>(i);
  constexpr std::uint64_t kSlice = 37;
  const std::uint64_t slices = (n + kSlice - 1) / kSlice;
  std::vector<std::thread> threads;
  for (std::uint64_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::uint64_t s = slices; s-- > 0;) {
        if (s % 4 != t) continue;
        const std::uint64_t begin = s * kSlice;
        const std::uint64_t count = std::min<std::uint64_t>(kSlice, n - begin);
        writer.write<T>(begin, std::span<const T>(values.get() + begin, count));
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  writer.commit();
}

}  // namespace facemote::test
