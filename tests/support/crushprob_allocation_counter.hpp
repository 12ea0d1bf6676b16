#ifndef CRUSHPROB_TEST_ALLOCATION_COUNTER_HPP
#define CRUSHPROB_TEST_ALLOCATION_COUNTER_HPP

// Counts every heap allocation of the test binary that includes this header, by
// replacing the global operator new and delete with malloc and free. Include it
// from one source file of a test executable only: a replacement function has
// one definition per program.

#include <atomic>
#include <cstdlib>
#include <new>

// The replacement pair is malloc/free, which g++ mistakes for a mismatch once it
// inlines them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace crushprob_test {
/// Heap allocations made so far by this test binary.
inline std::atomic<long> allocations{0};
}  // namespace crushprob_test

// Every form that is paired with these deletes is replaced, the nothrow ones
// too: std::stable_sort's buffer comes from nothrow new and goes back through
// plain delete, which AddressSanitizer reports as a mismatch when only one of
// the two is replaced.
void* operator new(std::size_t size) {
    ++crushprob_test::allocations;
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
    ++crushprob_test::allocations;
    return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

#endif
