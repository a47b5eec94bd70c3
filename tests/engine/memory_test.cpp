// engine/memory.hpp: after keep_freed_memory(), a frame-sized block comes from the heap (no mmap
// of its own), and freeing it gives the memory back to the heap, not to the system.
#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

#include "engine/memory.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fovea {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitizer = true;
#else
constexpr bool kSanitizer = false;
#endif
#else
constexpr bool kSanitizer = false;
#endif

TEST(Memory, AFrameSizedBlockComesFromTheHeapAndStaysThere) {
#if defined(__GLIBC__)
  if (kSanitizer) GTEST_SKIP() << "the sanitizer's allocator replaces glibc's";
  ASSERT_TRUE(keep_freed_memory());
  constexpr size_t kFrame = 640 * 480 * 3;
  const size_t mapped_before = mallinfo2().hblkhd;
  void* p = std::malloc(kFrame);
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, kFrame);
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "a frame got an mmap of its own";
  std::free(p);
  const size_t heap_after_free = mallinfo2().arena;
  void* q = std::malloc(kFrame);  // the same memory again
  EXPECT_EQ(mallinfo2().arena, heap_after_free) << "the heap was trimmed and grew again";
  std::free(q);
#else
  GTEST_SKIP() << "not glibc";
#endif
}

}  // namespace
}  // namespace fovea
