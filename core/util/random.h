// Seeded random numbers that are the same on every platform: std::mt19937_64's raw output is
// specified by the standard, its distributions are not. Every stochastic part of the model
// (neuron input noise, each search rotation's angle, wheel-speed noise) draws from a
// PortableRandom of its own stream, seeded by StreamSeed, so the same config and seed give the
// same run bit for bit, and one robot's draws do not depend on how many robots there are.
#ifndef BIOFORAGE_CORE_UTIL_RANDOM_H_
#define BIOFORAGE_CORE_UTIL_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

namespace bioforage {

// SplitMix64's finaliser: a bijection of 64-bit words that scatters nearby inputs.
constexpr uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The named streams of a run; a stream's seed mixes the run's seed, the stream and an id (the
// robot), so streams and robots draw independent sequences.
enum class RandomStream : uint64_t { kSearchTurn = 1, kWheelSpeed = 2, kEngage = 3 };

constexpr uint64_t StreamSeed(uint64_t seed, RandomStream stream, uint64_t id) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ static_cast<uint64_t>(stream)) ^ id);
}

class PortableRandom {
 public:
  explicit PortableRandom(uint64_t seed = 0) : engine_(seed) {}

  void Seed(uint64_t seed) {
    engine_.seed(seed);
    has_spare_ = false;
  }

  // Uniform in [0, 1), from the top 53 bits of one 64-bit draw.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Standard normal, by Marsaglia's polar method (two per pair of accepted draws).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double x, y, r;
    do {
      x = 2.0 * Uniform01() - 1.0;
      y = 2.0 * Uniform01() - 1.0;
      r = x * x + y * y;
    } while (r >= 1.0 || r == 0.0);
    const double f = std::sqrt(-2.0 * std::log(r) / r);
    spare_ = y * f;
    has_spare_ = true;
    return x * f;
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_RANDOM_H_
