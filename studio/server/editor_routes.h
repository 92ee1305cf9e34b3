// The studio's editor routes (docs/studio-api.md, "Editor"): the block catalog with the
// project's sub-diagrams, the check of an editor's text as if it were its file, canonical
// formatting merged with the text as opened, saving with a stamp, type questions, templates.
//
//   add_editor_routes(server, project);  // once, beside the other routes
#pragma once

#include <string>
#include <string_view>

namespace httplib {
class Server;
}

namespace formica::studio {

class ProjectDir;

/// The stamp of a file's bytes (X-Formica-Stamp, PUT /api/file): their SHA-256, in hex.
std::string file_stamp(std::string_view bytes);

/// Registers GET /api/catalog, POST /api/check, POST /api/format, PUT /api/file,
/// POST /api/file/new, POST /api/assignable and GET /api/templates. `project` must outlive
/// the server.
void add_editor_routes(httplib::Server& server, ProjectDir& project);

}  // namespace formica::studio
