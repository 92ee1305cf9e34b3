// vpl: what an imported MRDS VPL program needs beyond the other families. vpl.unsupported
// stands for a service operation Formica has no equivalent for: the diagram keeps its place
// and its wires, loads, shows and formats, but does not run (docs/blocks.md).
#include "blocks/library.h"
#include "engine/block/block.h"

namespace formica {

namespace {

struct Unsupported {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static constexpr Param<std::string> service{0};
  static constexpr Param<std::string> contract{1};
  static constexpr Param<std::string> operation{2};
  static constexpr Param<std::string> note{3};
  static constexpr Param<std::string> message{4};

  // "VPL service 'Sound Player' (http://...) operation 'Play'", and the note.
  static std::string what(SetupContext& s) {
    std::string text = "VPL service '" + s[service] + "' (contract " +
                       (s[contract].empty() ? std::string("unknown") : s[contract]) +
                       ") operation '" + s[operation] + "'";
    if (!s[note].empty()) text += " (" + s[note] + ")";
    return text;
  }

  // W080 when the diagram is checked or shown, E081 when it is to run (CompileOptions).
  static bool setup(SetupContext& s) {
    // The message's type, when someone knows it: the blocks that read its fields are checked.
    auto t = Type::parse(s[message]);
    if (!t) {
      SourceLoc at = s.param_loc(message);
      s.error("E037", "unknown type '" + s[message] + "'",
              "a Formica type, e.g. {Confidence: number, Text: string} (docs/diagram-format.md)",
              &at);
      return false;
    }
    s.set_output_type(out, *t);
    const std::string block =
        "block '" + s.path() + "' stands for " + what(s) + ", which Formica has no equivalent for";
    const std::string hint =
        "replace it with Formica blocks (docs/blocks.md) or delete it; formica run, formica test "
        "and the studio refuse to run a diagram while such a block is in it";
    if (s.for_running()) {
      // The block itself is set up, so that every such block downstream is named too; the
      // error alone stops the compilation.
      s.error("E081", block + ": the diagram does not run", hint);
      return true;
    }
    s.diagnostics().add("W080", s.loc(), block + ": the diagram loads but does not run", hint,
                        s.path());
    return true;
  }

  static BlockInfo info() {
    return BlockInfo("vpl.unsupported",
                     "A VPL service operation that Formica has no equivalent for, kept by the "
                     "importer: `formica check` warns (W080), and nothing runs the diagram (E081)")
        .optional_input(in, "in", Type::any(), "the message the operation was sent")
        .output(out, "out", Type::any(), "never emits; typed by `message`")
        .param(service, "service", Type::string(), Value(), "", "the VPL service's name")
        .param(contract, "contract", Type::string(), Value(""), "",
               "the service's contract URI; empty when unknown")
        .param(operation, "operation", Type::string(), Value(), "", "the operation called")
        .param(note, "note", Type::string(), Value(""), "",
               "why there is no equivalent (\"works on the LEGO NXT only\")")
        .param(message, "message", Type::string(), Value("any"), "",
               "the type of the message the operation answers or notifies, when known "
               "({Confidence: number, Text: string}): the blocks that read its fields are "
               "checked against it; \"any\" leaves them unchecked (E051, E052)")
        .on_setup(setup)
        .on_fire([](FireContext&) {});
  }
};

}  // namespace

void register_vpl_blocks(BlockRegistry& r) {
  r.add(Unsupported::info());
}

}  // namespace formica
