// `formica dot`: the compiled diagram as GraphViz DOT. `formica graph`: the diagram as
// written, drawn for people (engine/compile/diagram_dot.h), through Graphviz.
#include <ostream>

#include "blocks/library.h"
#include "cli/commands.h"
#include "cli/graphviz.h"
#include "engine/compile/compiler.h"
#include "engine/compile/diagram_dot.h"
#include "sim/run_files.h"

namespace formica::cli {

int dot(const std::string& file, std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  auto schedule = compile_file(file, standard_library(), diags);
  err << format_diagnostics(diags);
  if (!schedule) return kExitFailed;
  out << schedule_to_dot(*schedule);
  return kExitOk;
}

std::string graph_format(const GraphOptions& options) {
  if (!options.format.empty()) return options.format;
  for (const char* ext : {".png", ".dot", ".gv"}) {
    if (options.out.ends_with(ext)) return ext == std::string(".gv") ? "dot" : ext + 1;
  }
  return "svg";
}

namespace {

// The picture in its format: the DOT itself, or what Graphviz makes of it. False (with
// the reason on err) when Graphviz cannot.
bool render(const std::string& dot_text, const GraphOptions& options, std::string& picture,
            std::ostream& err) {
  const std::string format = graph_format(options);
  if (format == "dot") {
    picture = dot_text;
    return true;
  }
  std::vector<std::string> args;
  // neato -n2 keeps the positions the DOT gives, in points, and routes the wires.
  if (options.layout == "view") args = {"-Kneato", "-n2"};
  args.push_back("-T" + format);
  GraphvizRun r = run_graphviz(dot_text, args);
  if (r.missing) {
    err << "formica graph needs Graphviz's dot program: apt-get install graphviz\n";
    return false;
  }
  if (!r.ok) {
    err << "formica graph: Graphviz failed: " << (r.error.empty() ? "no picture" : r.error)
        << (r.error.ends_with("\n") ? "" : "\n");
    return false;
  }
  picture = std::move(r.output);
  return true;
}

}  // namespace

int graph(const GraphOptions& options, std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  DiagramDotOptions drawing;
  drawing.layout = options.layout == "view" ? DiagramLayout::View : DiagramLayout::Ranked;
  DiagramDot d = diagram_file_to_dot(options.file, standard_library(), diags, drawing);
  err << format_diagnostics(diags);
  if (d.dot.empty()) return kExitFailed;
  for (const auto& note : d.notes) err << "formica graph: note: " << note << "\n";
  std::string picture;
  if (!render(d.dot, options, picture, err)) return kExitFailed;
  if (options.out.empty()) {
    out.write(picture.data(), static_cast<std::streamsize>(picture.size()));
  } else if (std::string error; !sim::write_file_atomically(options.out, picture, error)) {
    err << "formica graph: " << error << "\n";
    return kExitFailed;
  }
  return diags.has_errors() ? kExitFailed : kExitOk;
}

}  // namespace formica::cli
