#pragma once
// Internal to perception/src: cells of a point cloud as packed integer keys, sorted by a stable
// radix sort, so that grouping points by cell is linear in the points and walks memory in order
// (the voxel grid and the outlier removal's grid in cloud_filters.cpp, the connected components
// in multiview.cpp). A hash map of cells, which these replaced, missed the cache on nearly every
// lookup once the cells outnumbered the cache: seconds on a million points.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tangent::perception::internal {

// Stable LSD radix sort of (key, index) pairs by key, in passes of at most 11 bits over the
// `bits` low bits that the keys use: linear in the points for any spread of the cloud.
inline void radixSortByKey(std::vector<std::uint64_t>* keys, std::vector<std::uint32_t>* index, int bits) {
  if (bits <= 0) return;
  const int passes = (bits + 10) / 11;
  const int digit = (bits + passes - 1) / passes;
  const std::uint64_t mask = (std::uint64_t{1} << digit) - 1;
  const std::size_t n = keys->size();
  std::vector<std::uint64_t> keys_out(n);
  std::vector<std::uint32_t> index_out(n);
  std::vector<std::size_t> start(static_cast<std::size_t>(mask) + 1);
  for (int pass = 0; pass < passes; ++pass) {
    const int shift = pass * digit;
    std::fill(start.begin(), start.end(), 0);
    for (const std::uint64_t k : *keys) ++start[static_cast<std::size_t>((k >> shift) & mask)];
    std::size_t sum = 0;
    for (std::size_t& s : start) {
      const std::size_t count = s;
      s = sum;
      sum += count;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t k = (*keys)[i];
      const std::size_t to = start[static_cast<std::size_t>((k >> shift) & mask)]++;
      keys_out[to] = k;
      index_out[to] = (*index)[i];
    }
    keys->swap(keys_out);
    index->swap(index_out);
  }
}

inline int bitWidth(std::uint64_t v) {
  int bits = 0;
  for (; v != 0; v >>= 1) ++bits;
  return bits;
}

// v << bits, and v >> bits, defined for every bits >= 0 (a shift by 64 is not, in C++)
inline std::uint64_t shiftLeft(std::uint64_t v, int bits) { return bits >= 64 ? 0 : v << bits; }
inline std::uint64_t shiftRight(std::uint64_t v, int bits) { return bits >= 64 ? 0 : v >> bits; }
inline std::uint64_t lowBits(int bits) { return bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1; }

}  // namespace tangent::perception::internal
