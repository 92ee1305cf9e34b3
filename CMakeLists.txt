cmake_minimum_required(VERSION 3.20)
project(formica LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(FORMICA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FORMICA_BENCH "Build the benchmarks in bench/" ON)
option(FORMICA_TESTS "Build the tests in tests/" ON)
option(FORMICA_CHECKED "Compile FORMICA_ASSERT and the blocks' own invariant checks in" OFF)
option(FORMICA_STUDIO_WEB "Build the studio's web application (npm, Vite) and its browser tests" ON)
option(FORMICA_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)

# Warnings are errors in our own code only; third-party headers come in as SYSTEM.
set(FORMICA_WARNINGS -Wall -Wextra -Werror -Wno-missing-field-initializers)

if(FORMICA_CHECKED)
  add_compile_definitions(FORMICA_CHECKED=1)
endif()

# The fuzz build instruments every library for coverage and ASan+UBSan, not only the
# targets, so that libFuzzer sees (and the sanitizers check) the code it feeds.
if(FORMICA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FORMICA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

function(formica_target name)
  target_compile_options(${name} PRIVATE ${FORMICA_WARNINGS})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# A library of every .cpp in a folder, or in it and its sub-folders with RECURSE (an
# interface target while the folder is empty).
function(formica_library name)
  cmake_parse_arguments(ARG "RECURSE" "" "DEPS" ${ARGN})
  if(ARG_RECURSE)
    file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  endif()
  if(sources)
    add_library(${name} STATIC ${sources})
    formica_target(${name})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

add_subdirectory(engine)
add_subdirectory(blocks)
add_subdirectory(sim)
add_subdirectory(vpl)
add_subdirectory(studio)
add_subdirectory(cli)
if(FORMICA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FORMICA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FORMICA_BENCH)
  add_subdirectory(bench)
endif()
