// A random stream whose numbers are the same on every platform and library:
// std::mt19937_64's sequence is fixed by the standard, but the standard
// distributions are not, so the conversion to double is done here.
#pragma once

#include <cstdint>
#include <random>

namespace rockdem {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace rockdem
