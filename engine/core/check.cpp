#include "engine/core/check.h"

#include <cstdio>
#include <cstdlib>

namespace formica {

void assertion_failed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: FORMICA_ASSERT(%s) failed: %s\n", file, line, condition, message);
  std::abort();
}

}  // namespace formica
