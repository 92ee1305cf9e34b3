// libFuzzer target for case files (formica-cases/1, engine/run/cases.h): any bytes must give
// coded diagnostics or case results, never crash or hang. A file that loads is run: its
// inline diagram is compiled with the standard library and every case's steps are sent to
// it, so that the loader, the compiler, the runtime and the blocks all see fuzzed input.
// Build and run: docs/reliability.md, "Fuzzing".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "blocks/library.h"
#include "engine/run/cases.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace formica;
  Diagnostics diags;
  (void)run_case_text(std::string_view(reinterpret_cast<const char*>(data), size),
                      "/nonexistent/formica-fuzz/fuzz.cases.json", standard_library(), diags);
  return 0;
}
