#pragma once
// Internal: seeded randomness whose values are the same on every standard library.
// std::normal_distribution and std::uniform_real_distribution are implementation-defined, so
// only the engine (whose output the standard fixes) comes from <random>.

#include <cmath>
#include <cstdint>
#include <random>

namespace tangent::render::detail {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // uniform in [0, 1), 53 random bits
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // standard normal, Box-Muller (both values of a pair are not cached: one draw, one stream)
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// splitmix64: decorrelated seeds for sub-streams (per camera, per frame)
inline std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace tangent::render::detail
