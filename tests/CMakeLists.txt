find_package(GTest REQUIRED)
pkg_check_modules(PUGIXML IMPORTED_TARGET pugixml)
include(GoogleTest)

# One test program per area, so that each area builds and runs on its own.
function(formica_tests area lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(name formica_${area}_tests)
  add_executable(${name} ${sources})
  formica_target(${name})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main GTest::gmock ZLIB::ZLIB)
  if(PUGIXML_FOUND)
    target_link_libraries(${name} PRIVATE PkgConfig::PUGIXML)
    target_compile_definitions(${name} PRIVATE FORMICA_HAVE_PUGIXML=1)
  endif()
  target_compile_definitions(${name} PRIVATE
    FORMICA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FORMICA_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FORMICA_VPL_CORPUS="${PROJECT_SOURCE_DIR}/../shared/vpl-corpus")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

formica_tests(engine formica_blocks)
formica_tests(blocks formica_blocks)
formica_tests(sim formica_sim)
formica_tests(cli formica_cli)
formica_tests(studio formica_cli)
formica_tests(vpl formica_cli)
# The VPL fuzz target's entry function, run on its seeds by tests/vpl/fuzz_seeds_test.cpp.
target_sources(formica_vpl_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz/vpl_fuzz.cpp)
# Every fuzz target's entry function on its seeds and on the crashes fuzz runs found
# (tests/data/fuzz/<target>/), as an ordinary test of each build (docs/reliability.md).
function(formica_fuzz_replay name lib)
  add_executable(${name}_replay ${PROJECT_SOURCE_DIR}/tests/fuzz/${name}.cpp
                                ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
  formica_target(${name}_replay)
  target_link_libraries(${name}_replay PRIVATE ${lib})
  list(TRANSFORM ARGN PREPEND ${PROJECT_SOURCE_DIR}/)
  add_test(NAME FuzzReplay.${name} COMMAND ${name}_replay ${ARGN})
  set_tests_properties(FuzzReplay.${name} PROPERTIES TIMEOUT 600)
endfunction()
formica_fuzz_replay(diagram_fuzz formica_blocks diagrams tests/data/bad tests/data/sub
                    tests/data/fuzz/diagram_fuzz)
formica_fuzz_replay(scenario_fuzz formica_sim diagrams/scenarios tests/data/bad-scenarios
                    tests/data/fuzz/scenario_fuzz)
formica_fuzz_replay(case_fuzz formica_blocks tests/data/rules tests/data/rules-selftest
                    tests/data/fuzz/case_fuzz)
formica_fuzz_replay(expr_fuzz formica_engine tests/data/fuzz/expr_fuzz)
# The command-line tests also run the program itself (FORMICA_BINARY_DIR/cli/formica).
add_dependencies(formica_cli_tests formica)
# The docs and comments against the tree (reads files only, links no library).
formica_tests(docs "")

# The JSON Schemas of docs/schema/ (formica schema) against every shipped file, with a real
# validator (Debian's python3-jsonschema): scripts/validate-schemas.py says what it checks.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME schema_validates_shipped_files
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/validate-schemas.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The validator fails when a file breaks the schema: an unknown parameter, named as a file
  # that must validate.
  add_test(NAME schema_validator_fails_on_a_broken_file
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/validate-schemas.py
                   tests/data/bad/E030-unknown-parameter.diagram.json
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(schema_validator_fails_on_a_broken_file PROPERTIES WILL_FAIL TRUE)
endif()

# The studio's web application (studio/web/tests/, node --test): its pure parts, and the
# browser tests that drive Debian's Chromium against `formica studio` (only where it is).
if(TARGET formica_studio_web)
  find_program(NODE_EXECUTABLE node)
  find_program(CHROMIUM_EXECUTABLE chromium)
  add_test(NAME StudioWeb.Units COMMAND ${NODE_EXECUTABLE} --test tests/units.test.mjs tests/editor-doc.test.mjs
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/studio/web)
  if(CHROMIUM_EXECUTABLE)
    add_test(NAME StudioWeb.Browser COMMAND ${NODE_EXECUTABLE} --test tests/studio.test.mjs tests/editor.test.mjs tests/walkthrough.test.mjs tests/tutorial.test.mjs
                     tests/vpl-import.test.mjs
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/studio/web)
    set_tests_properties(StudioWeb.Browser PROPERTIES
      ENVIRONMENT "FORMICA_BUILD_DIR=${CMAKE_BINARY_DIR};FORMICA_STUDIO_DIST=${CMAKE_BINARY_DIR}/studio/web-dist;CHROMIUM=${CHROMIUM_EXECUTABLE}"
      TIMEOUT 900 RUN_SERIAL TRUE)
  endif()
endif()
