// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The replaced global allocation functions that count every C++ heap allocation in
/// `no_alloc::new_calls` (helpers/no_alloc.hpp, included first). Every replaceable form is
/// replaced, so that nothing mixes with the runtime's own (the sanitizers check that new and
/// delete match). Include this header in exactly ONE translation unit of an executable: the
/// definitions are not inline, as the language requires of replacements.
#pragma once

#include "helpers/no_alloc.hpp"

#include <cstdlib>
#include <new>

namespace no_alloc {
inline void* counted(std::size_t n) {
  ++new_calls;
  return std::malloc(n == 0 ? 1 : n);
}
inline void* counted_or_throw(std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
}  // namespace no_alloc

void* operator new(std::size_t n) { return no_alloc::counted_or_throw(n); }
void* operator new[](std::size_t n) { return no_alloc::counted_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return no_alloc::counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return no_alloc::counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
