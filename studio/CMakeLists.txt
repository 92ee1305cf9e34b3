# Formica Studio: the C++ server (server/, a library the `formica studio` command links) and
# the web application it serves (web/, TypeScript built by Vite; docs/studio.md).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_subdirectory(server)

# The bundle is built into the build folder whenever its sources change, and the server
# looks for it there (a path fixed at build time; FORMICA_STUDIO_WEB overrides it).
set(FORMICA_STUDIO_WEB_DIR ${CMAKE_BINARY_DIR}/studio/web-dist)
target_compile_definitions(formica_studio PRIVATE FORMICA_STUDIO_WEB_DIR="${FORMICA_STUDIO_WEB_DIR}")
find_program(NPM_EXECUTABLE npm)
if(NOT FORMICA_STUDIO_WEB)
  # The sanitizer and checked builds test the server; the normal build tests the page.
elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json AND NPM_EXECUTABLE)
  file(GLOB_RECURSE web_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*)
  add_custom_command(
    OUTPUT ${FORMICA_STUDIO_WEB_DIR}/index.html
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/build-studio.sh ${FORMICA_STUDIO_WEB_DIR}
    DEPENDS ${web_sources} web/package.json web/package-lock.json web/index.html
            web/vite.config.ts ${PROJECT_SOURCE_DIR}/scripts/build-studio.sh
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Building the studio's web application (Vite)"
    VERBATIM)
  add_custom_target(formica_studio_web ALL DEPENDS ${FORMICA_STUDIO_WEB_DIR}/index.html)
elseif(NOT NPM_EXECUTABLE)
  message(WARNING "npm not found: the studio's web application is not built "
                  "(scripts/install-deps.sh installs Node and npm)")
endif()
