/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvAddressSanitizer_h
#define tvAddressSanitizer_h

// TUBEVOTE_ASAN is defined in a build with AddressSanitizer (GCC or clang).
// Its shadow memory, red zones and quarantine (freed blocks kept, 256 MB by
// default) make the resident set a measure of the sanitizer, not of the
// program: the tests that measure memory run in the Release build, and
// LSan checks the leaks in this one.
#if defined(__SANITIZE_ADDRESS__)
#  define TUBEVOTE_ASAN 1
#elif defined(__has_feature)
#  if __has_feature(address_sanitizer)
#    define TUBEVOTE_ASAN 1
#  endif
#endif

#endif
