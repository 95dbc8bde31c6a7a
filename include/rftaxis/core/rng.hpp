#pragma once
// Reproducible randomness. One named engine (xoshiro256**, Blackman & Vigna 2018) seeded through
// SplitMix64, and our own uniform/normal transforms, so a seed gives bit-identical draws on every
// standard library. Seeds are derived, never global: derive_seed(parent, index) for episodes and
// derive_seed(parent, Stream) for the components of one episode (common random numbers).
#include <array>
#include <cstdint>
#include <string_view>

namespace rftaxis {

/// SplitMix64 finaliser: a bijective 64-bit mix (Steele, Lea & Flood 2014).
std::uint64_t mix64(std::uint64_t x);

/// The independent random streams of one episode. Changing motor noise leaves the channel alone.
enum class Stream : std::uint64_t {
  kChannel = 1,     ///< per-node choices of the environment (reserved)
  kShadowing = 2,   ///< correlated shadowing realisation
  kFading = 3,      ///< small-scale multipath realisation
  kMotor = 4,       ///< motor noise, hover jitter
  kSensor = 5,      ///< per-packet noise and loss
  kPerturbation = 6,///< SPSA/RDSA perturbations, chemotaxis tumbles
  kStart = 7,       ///< random start positions
};

/// Child seed for element `index` of a family (episode k of a Monte Carlo run, node i, ...).
std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t index);
/// Child seed for one stream of an episode.
std::uint64_t derive_seed(std::uint64_t parent, Stream stream);
/// Child seed named by a tag (hashed with FNV-1a); for streams that have no enum value.
std::uint64_t derive_seed(std::uint64_t parent, std::string_view tag);

/// xoshiro256** engine with the draws the project needs. Satisfies UniformRandomBitGenerator.
class Rng {
 public:
  using result_type = std::uint64_t;
  explicit Rng(std::uint64_t seed);

  std::uint64_t seed() const { return seed_; }  ///< The seed it was built from (for replay).
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()();

  double uniform();                        ///< U[0, 1), 53 random bits.
  double uniform(double lo, double hi);    ///< U[lo, hi).
  double normal();                         ///< N(0, 1), Box-Muller (no cached state).
  double normal(double mean, double sigma);
  double rademacher();                     ///< +1 or -1 with probability 1/2 each.
  std::uint64_t below(std::uint64_t n);    ///< Uniform integer in [0, n), n > 0 (Lemire).

 private:
  std::array<std::uint64_t, 4> s_{};
  std::uint64_t seed_;
};

}  // namespace rftaxis
