#pragma once
// Core self-check: a deterministic exercise of the core's building blocks that a binary can run at
// start-up (preflight) or from the command line. Pure computation; returns what it checked.
#include <cstdint>

namespace irbl {

struct SelfCheckReport {
  std::uint32_t checks_run = 0;
  std::uint32_t checks_failed = 0;
  /// Name of the first failing check, or nullptr when all passed.
  const char* first_failure = nullptr;
  [[nodiscard]] bool ok() const { return checks_failed == 0; }
};

/// Runs every core self-check. Allocation-free.
SelfCheckReport run_core_self_check();

}  // namespace irbl
