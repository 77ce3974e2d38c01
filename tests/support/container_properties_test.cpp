// RapidCheck properties: StaticVector behaves like a std::vector truncated at its capacity.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <vector>

#include "irbl/support/static_vector.hpp"

RC_GTEST_PROP(StaticVectorProperty, PushSequenceEqualsPrefixOfVector, (const std::vector<int>& input)) {
  irbl::StaticVector<int, 20> sv;
  std::size_t refused = 0;
  for (int v : input) {
    if (sv.push_back(v) == irbl::ContainerStatus::kFull) ++refused;
  }
  const std::size_t kept = std::min<std::size_t>(input.size(), 20);
  RC_ASSERT(sv.size() == kept);
  RC_ASSERT(refused == input.size() - kept);
  for (std::size_t i = 0; i < kept; ++i) RC_ASSERT(sv[i] == input[i]);
}
