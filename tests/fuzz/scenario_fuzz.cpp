// libFuzzer target for scenario files (formica-scenario/1, sim/scenario.h): any bytes must
// load or give coded diagnostics, never crash or hang. A scenario that loads must also build:
// its world, obstacles and robots are made and stepped a few times, so that a value the
// loader let through and the world refuses (std::invalid_argument) is a finding too. The
// robots' diagrams are not read (the path names no folder), so that a run takes
// microseconds; diagram_fuzz covers them. Build and run: docs/reliability.md, "Fuzzing".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sim/scenario.h"
#include "sim/world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace formica;
  Diagnostics diags;
  auto spec = sim::load_scenario_text(std::string_view(reinterpret_cast<const char*>(data), size),
                                      "/nonexistent/formica-fuzz/fuzz.scenario.json", diags);
  if (!spec || diags.has_errors()) return 0;
  sim::World world(spec->world);
  for (const auto& o : spec->obstacles) world.add_obstacle(o.def);
  for (const auto& r : spec->robots) world.add_robot(r.def);
  world.start();
  for (int i = 0; i < 5; ++i) world.step();
  return 0;
}
