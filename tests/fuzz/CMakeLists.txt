# Fuzz targets, one per file format (clang only).
foreach(name diagram_fuzz vpl_fuzz)
  add_executable(${name} ${name}.cpp)
  formica_target(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(diagram_fuzz PRIVATE formica_blocks)
target_link_libraries(vpl_fuzz PRIVATE formica_vpl)
