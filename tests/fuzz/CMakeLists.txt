# Fuzz targets, one per file format (clang only).
foreach(name diagram_fuzz)
  add_executable(${name} ${name}.cpp)
  formica_target(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE formica_blocks)
endforeach()
