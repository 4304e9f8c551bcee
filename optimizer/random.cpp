#include "random.hpp"

#include <algorithm>
#include <cmath>

namespace deburr {

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Rng Rng::from_seed_word(std::uint64_t x) {
  Rng rng;
  for (std::uint64_t& word : rng.state_) word = splitmix64(x);
  return rng;
}

Rng Rng::for_generation(std::uint64_t seed, std::uint64_t generation) {
  return from_seed_word((seed * 0x9E3779B97F4A7C15ull) ^
                        ((generation + 0x632BE59BD9B4E019ull) * 0xD1B54A32D192ED03ull));
}

// The offset is "workpiec" in ASCII, in place of the generations' 0x632B...
Rng Rng::for_workpiece(std::uint64_t seed, std::uint64_t index) {
  return from_seed_word((seed * 0x9E3779B97F4A7C15ull) ^
                        ((index + 0x776F726B70696563ull) * 0xD1B54A32D192ED03ull));
}

std::uint64_t Rng::epoch_seed(std::uint64_t seed, std::uint64_t epoch) {
  if (epoch == 0) return seed;
  std::uint64_t x = (seed * 0x9E3779B97F4A7C15ull) ^ (epoch * 0xD1B54A32D192ED03ull);
  return splitmix64(x) | (std::uint64_t{1} << 63);
}

std::uint64_t Rng::next() {
  std::array<std::uint64_t, 4>& s = state_;
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double Rng::u01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::uniform(double a, double b) { return a + (b - a) * u01(); }

int Rng::below(int n) { return std::min(static_cast<int>(std::floor(u01() * n)), n - 1); }

}  // namespace deburr
