// Rule 9: the same diagrams and inputs give a bit-identical trace, run twice, and with the
// instances created in a different order. Messages between instances arrive in the next
// microstep, so no instance sees another's output of the same instant.
#include <gtest/gtest.h>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/run/runtime.h"
#include "support/paths.h"

namespace formica {
namespace {

std::shared_ptr<const Schedule> relay() {
  // Each instance counts its ticks and passes messages on with its own offset; the chain
  // of instances makes cross-instance ordering visible in the trace.
  static std::shared_ptr<const Schedule> schedule = [] {
    Diagnostics diags;
    auto s =
        compile_file((formica::testing::data_dir() / "determinism" / "relay.diagram.json").string(),
                     standard_library(), diags);
    EXPECT_TRUE(s) << format_diagnostics(diags);
    return s;
  }();
  return schedule;
}

uint64_t run(const std::vector<std::string>& creation_order, std::string* text = nullptr) {
  Runtime runtime;
  std::map<std::string, InstanceId> ids;
  for (const auto& name : creation_order) ids[name] = runtime.add(relay(), name);
  // r0 -> r1 -> r2 -> r3 -> r0: a ring, so every instance both sends and receives.
  for (int i = 0; i < 4; ++i) {
    std::string from = "r" + std::to_string(i);
    std::string to = "r" + std::to_string((i + 1) % 4);
    runtime.connect(ids[from], "out", ids[to], "in");
  }
  StringTrace trace;
  runtime.set_trace(&trace);
  runtime.start();
  runtime.post_input(ids["r0"], "in", from_seconds(0.05), Value(1.0));
  runtime.run_until(from_seconds(5));
  if (text) *text = trace.text();
  return trace.hash();
}

TEST(Determinism, SameRunTwiceIsBitIdentical) {
  std::string a;
  std::string b;
  uint64_t h1 = run({"r0", "r1", "r2", "r3"}, &a);
  uint64_t h2 = run({"r0", "r1", "r2", "r3"}, &b);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 1000u) << "the trace should record real activity";
}

TEST(Determinism, CreationOrderDoesNotMatter) {
  std::string a;
  std::string b;
  run({"r0", "r1", "r2", "r3"}, &a);
  run({"r3", "r1", "r0", "r2"}, &b);
  EXPECT_EQ(a, b);
}

TEST(Determinism, MessagesArriveInTheNextMicrostep) {
  std::string text;
  run({"r0", "r1", "r2", "r3"}, &text);
  // r0 receives at (0.05 s, 0) and sends 0.05 s later; r1 receives at microstep 1 of that instant.
  EXPECT_NE(text.find("\t100000000\t1\tr1\tinputs.in.out\t"), std::string::npos)
      << text.substr(0, 2000);
}

}  // namespace
}  // namespace formica
