// Three levels of checks (see CONVENTIONS.md):
//   CW_DCHECK(cond)       debug-only assert for internal invariants;
//   CW_CHECK(cond, msg)   always on: aborts with file, line and message when an
//                         invariant the code relies on is broken;
//   throw InputError(...) (errors.h) for anything a user can get wrong.
#pragma once

#include <cstdio>
#include <cstdlib>

#define CW_CHECK(cond, msg)                                                   \
  do {                                                                        \
    if (!(cond)) {                                                            \
      std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", __FILE__,         \
                   __LINE__, #cond, (msg));                                   \
      std::abort();                                                           \
    }                                                                         \
  } while (false)

#ifndef NDEBUG
#define CW_DCHECK(cond) CW_CHECK(cond, "debug check")
#else
#define CW_DCHECK(cond) \
  do {                  \
  } while (false && (cond))
#endif
