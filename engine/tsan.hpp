#pragma once
// Happens-before edges ThreadSanitizer cannot see: Debian's oneTBB is not built with TSan, so a
// task handed to task_group::run looks unsynchronised with the thread that spawned it. The
// runtime releases on the object a task works on before spawning it and acquires at the start
// of the task (DESIGN §12). No-ops in other builds.

#if defined(__SANITIZE_THREAD__)
#define FOVEA_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FOVEA_TSAN 1
#endif
#endif

#ifdef FOVEA_TSAN
#define FOVEA_NO_TSAN __attribute__((no_sanitize("thread")))
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

#ifndef FOVEA_NO_TSAN
#define FOVEA_NO_TSAN
#endif

namespace fovea {

inline void tsan_release([[maybe_unused]] const void* p) {
#ifdef FOVEA_TSAN
  __tsan_release(const_cast<void*>(p));
#endif
}
inline void tsan_acquire([[maybe_unused]] const void* p) {
#ifdef FOVEA_TSAN
  __tsan_acquire(const_cast<void*>(p));
#endif
}

}  // namespace fovea
