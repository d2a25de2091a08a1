#pragma once
// Which sanitizers instrument this build, for g++ (__SANITIZE_*__) and clang
// (__has_feature) alike: TOPOMATCH_ASAN and TOPOMATCH_TSAN are 1 or 0.

#if defined(__SANITIZE_ADDRESS__)
#define TOPOMATCH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TOPOMATCH_ASAN 1
#endif
#endif
#ifndef TOPOMATCH_ASAN
#define TOPOMATCH_ASAN 0
#endif

#if defined(__SANITIZE_THREAD__)
#define TOPOMATCH_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TOPOMATCH_TSAN 1
#endif
#endif
#ifndef TOPOMATCH_TSAN
#define TOPOMATCH_TSAN 0
#endif
