#pragma once
// EIGEN_RUNTIME_NO_MALLOC helper. When the build defines EIGEN_RUNTIME_NO_MALLOC (the dev preset
// does, uniformly for every translation unit), Eigen asserts on any heap allocation made while
// this scope is alive. In builds without it the scope does nothing and kEigenMallocCheck is false,
// so a test can GTEST_SKIP() its death test instead of passing vacuously.
#include <Eigen/Core>

namespace irbl::test {

#ifdef EIGEN_RUNTIME_NO_MALLOC
inline constexpr bool kEigenMallocCheck = true;
class EigenNoMallocScope {
 public:
  EigenNoMallocScope() : was_allowed_(Eigen::internal::is_malloc_allowed()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~EigenNoMallocScope() { Eigen::internal::set_is_malloc_allowed(was_allowed_); }
  EigenNoMallocScope(const EigenNoMallocScope&) = delete;
  EigenNoMallocScope& operator=(const EigenNoMallocScope&) = delete;

 private:
  bool was_allowed_;
};
#else
inline constexpr bool kEigenMallocCheck = false;
class EigenNoMallocScope {
 public:
  EigenNoMallocScope() {}   // user-provided: a scope variable is "used" in both build kinds
  ~EigenNoMallocScope() {}  // NOLINT(modernize-use-equals-default)
  EigenNoMallocScope(const EigenNoMallocScope&) = delete;
  EigenNoMallocScope& operator=(const EigenNoMallocScope&) = delete;
};
#endif

}  // namespace irbl::test
