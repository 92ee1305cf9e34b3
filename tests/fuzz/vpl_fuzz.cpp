// libFuzzer target for the VPL importer (vpl/import.h): any bytes, gzip-compressed or plain
// XML, must give a project or coded diagnostics, never a crash or a hang; the root diagram
// an import writes is then checked by the engine, so that the translation's output is fed
// to the loader and the compiler too. Build and run (docs/reliability.md):
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DFORMICA_FUZZ=ON
//   cmake --build build-fuzz --target vpl_fuzz
//   build-fuzz/tests/fuzz/vpl_fuzz -dict=tests/fuzz/vpl.dict CORPUS tests/fuzz/seeds/vpl
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sim/file_check.h"
#include "vpl/import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace formica;
  Diagnostics diags;
  vpl::Limits limits;
  limits.max_inflated_bytes = 4u << 20;  // a bomb stops sooner; real diagrams are far smaller
  auto project = vpl::import_bytes(std::string_view(reinterpret_cast<const char*>(data), size),
                                   "fuzz", diags, limits);
  if (project && !project->files.empty()) {
    const auto& [path, text] = project->files.front();
    sim::check_text(text, "/nonexistent/formica-fuzz/" + path);
  }
  return 0;
}
