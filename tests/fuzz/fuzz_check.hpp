#pragma once
// Invariant checks of the fuzz entry points. A broken invariant aborts, so libFuzzer records the
// input as a crash and the corpus replay fails; the condition and its line go to stderr.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#define IRBL_FUZZ_CHECK(cond)                                                                \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "%s:%d: fuzz invariant broken: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)

namespace irbl::fuzz {
/// A typed result has a name: its to_string() did not fall through to the "?" / "unknown" default.
inline bool named(const char* s) {
  return s != nullptr && *s != '\0' && std::strcmp(s, "?") != 0 && std::strcmp(s, "unknown") != 0;
}
}  // namespace irbl::fuzz
