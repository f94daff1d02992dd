#pragma once
// FACEMOTE_AVX2_CLONE before a function with a vectorized loop: an AVX2 clone beside the
// baseline one, chosen once at load (an ifunc). None off x86-64, nor under ThreadSanitizer,
// whose instrumented ifunc resolvers run before its runtime is set up (a crash at load).
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FACEMOTE_NO_VECTOR_CLONES 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define FACEMOTE_NO_VECTOR_CLONES 1
#endif

#if defined(__x86_64__) && !defined(FACEMOTE_NO_VECTOR_CLONES)
#define FACEMOTE_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define FACEMOTE_AVX2_CLONE
#endif
