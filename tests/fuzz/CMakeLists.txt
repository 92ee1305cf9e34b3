# Fuzz targets, one per file format (clang only; docs/reliability.md, "Fuzzing"). The
# libraries they call are instrumented for coverage too (FORMICA_FUZZ in CMakeLists.txt).
foreach(name diagram_fuzz scenario_fuzz case_fuzz expr_fuzz vpl_fuzz)
  add_executable(${name} ${name}.cpp)
  formica_target(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(diagram_fuzz PRIVATE formica_blocks)
target_link_libraries(scenario_fuzz PRIVATE formica_sim)
target_link_libraries(case_fuzz PRIVATE formica_blocks)
target_link_libraries(expr_fuzz PRIVATE formica_engine)
target_link_libraries(vpl_fuzz PRIVATE formica_vpl)
