#pragma once
// RFTAXIS_TEST_SEED overrides a statistical test's seed, so that a test can be checked on other
// seeds than its own (e.g. `for s in 1 2 3; do RFTAXIS_TEST_SEED=$s ./seek_test --gtest_filter=...; done`).
#include <cstdint>
#include <cstdlib>

namespace rftaxis::testing {

inline std::uint64_t testing_seed(std::uint64_t fallback) {
  const char* env = std::getenv("RFTAXIS_TEST_SEED");
  return env ? std::strtoull(env, nullptr, 10) : fallback;
}

}  // namespace rftaxis::testing
