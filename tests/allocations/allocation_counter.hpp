#pragma once
// The heap allocations of this test program, counted: allocation_counter.cpp replaces malloc
// and its kin (which operator new, Eigen and SuiteSparse's KLU all call) through glibc's
// __libc_* entry points, so the allocation tests are a program of their own. Under
// AddressSanitizer, which owns malloc, nothing is counted (FETIRE_COUNTS_ALLOCATIONS unset):
// the tests then say so and pass.

#include <atomic>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define FETIRE_COUNTS_ALLOCATIONS 1
#endif

namespace fetire::test {

/// While true, every allocation adds one to `allocations`.
extern std::atomic<bool> counting;
extern std::atomic<long long> allocations;

/// Counts the allocations of f().
template <typename F>
long long allocations_of(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load();
}

} // namespace fetire::test
