find_package(CLI11 2.1 REQUIRED CONFIG)
# The command as a library (one file a subcommand, app.cpp the command line), so that the
# tests call it as main() does.
add_library(formica_cli STATIC app.cpp catalog.cpp check.cpp fmt.cpp graph.cpp graphviz.cpp import_vpl.cpp layouts.cpp replay.cpp
                              report.cpp run.cpp run_console.cpp schema.cpp studio.cpp test.cpp)
formica_target(formica_cli)
target_link_libraries(formica_cli PUBLIC formica_sim formica_vpl formica_studio CLI11::CLI11)
target_compile_definitions(formica_cli PRIVATE FORMICA_VERSION="${PROJECT_VERSION}")
add_executable(formica main.cpp)
formica_target(formica)
target_link_libraries(formica PRIVATE formica_cli)
