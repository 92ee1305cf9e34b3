// libFuzzer target for diagram files: any bytes must give diagnostics, never a crash or a
// hang. Build with clang: cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DFORMICA_FUZZ=ON
// and run build-fuzz/tests/fuzz/diagram_fuzz tests/data/rules tests/data/sub.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace formica;
  Diagnostics diags;
  auto spec = load_diagram_text(std::string_view(reinterpret_cast<const char*>(data), size),
                                "fuzz.diagram.json", diags);
  if (spec) compile(*spec, standard_library(), diags);
  return 0;
}
