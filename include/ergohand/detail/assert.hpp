// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// ERGOHAND_ASSERT(condition, message): a precondition check for sizes, indices and call order
/// that costs nothing in release builds. It is on when NDEBUG is not defined (Debug builds,
/// and so the sanitizer suite) or when ERGOHAND_ENABLE_ASSERTS is defined, and off when
/// ERGOHAND_DISABLE_ASSERTS is defined. A failed check prints the condition, the message and
/// the place to stderr and aborts: it marks a programming error, not bad data (bad data gets a
/// Validation or an Error).
#pragma once

#if defined(ERGOHAND_DISABLE_ASSERTS)
#define ERGOHAND_ASSERTS_ENABLED 0
#elif defined(ERGOHAND_ENABLE_ASSERTS) || !defined(NDEBUG)
#define ERGOHAND_ASSERTS_ENABLED 1
#else
#define ERGOHAND_ASSERTS_ENABLED 0
#endif

#if ERGOHAND_ASSERTS_ENABLED
#include <cstdio>
#include <cstdlib>

namespace ergohand::detail {
[[noreturn]] inline void assertion_failed(const char* condition, const char* message,
                                          const char* file, int line) noexcept {
  std::fprintf(stderr, "ergohand: precondition failed: %s (%s) at %s:%d\n", message, condition,
               file, line);
  std::abort();
}
}  // namespace ergohand::detail

#define ERGOHAND_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)       \
               : ::ergohand::detail::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
#define ERGOHAND_ASSERT(condition, message) static_cast<void>(0)
#endif
