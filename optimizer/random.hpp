// The random numbers of the search (SPEC 7, normative): xoshiro256** with one
// stream per generation, seeded from the run seed and the generation index, so
// a run is reproducible on any machine, with any number of threads, and after
// a resume.
#pragma once

#include <array>
#include <cstdint>

namespace deburr {

class Rng {
 public:
  // The stream of generation `generation` of a run seeded with `seed`.
  static Rng for_generation(std::uint64_t seed, std::uint64_t generation);

  // The stream of workpiece `index` of a set seeded with `seed`
  // (optimizer/workpiece_generator.hpp): seeded as a generation's, with an
  // offset of its own, so that no workpiece shares a stream with the
  // generation of the same number.
  static Rng for_workpiece(std::uint64_t seed, std::uint64_t index);

  // The seed that set `seed`'s workpieces are drawn with in epoch `epoch` of
  // a resampling job (the job key resample): `seed` itself in epoch 0, else
  // the two mixed by splitmix64 with the top bit set. So it is above every
  // seed a job or `deburr workpieces` can give (at most 2^53 - 1): no set's
  // workpiece i shares a stream with a resampled one, and two epochs, or two
  // seeds, share one only by a 2^-63 chance.
  static std::uint64_t epoch_seed(std::uint64_t seed, std::uint64_t epoch);

  std::uint64_t next();
  double u01();                        // (next() >> 11) * 2^-53, in [0, 1)
  double uniform(double a, double b);  // a + (b - a) u01()
  int below(int n);                    // min(floor(u01() n), n - 1)

 private:
  // The stream whose state splitmix64 draws from `x`.
  static Rng from_seed_word(std::uint64_t x);

  std::array<std::uint64_t, 4> state_{};
};

}  // namespace deburr
