// Whether this build runs under AddressSanitizer (scripts/sanitize): GCC says so with a macro,
// clang with a feature. For the few tests whose figure is not rig's under it (peak RSS is the
// shadow memory's) or whose simulated time ASan's slowdown stretches.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define RIG_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIG_UNDER_ASAN 1
#endif
#endif
#ifndef RIG_UNDER_ASAN
#define RIG_UNDER_ASAN 0
#endif
