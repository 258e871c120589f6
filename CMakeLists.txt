# One build for both targets: native (tests, benchmarks, CLI) and Emscripten (the app, the embind module and
# the CLI for node). `scripts/build` drives it; dependency discovery lives in cmake/.
cmake_minimum_required(VERSION 3.20)
project(skylantern VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(SKY_BUILD_TESTS "Build the tests" ON)
option(SKY_BUILD_BENCH "Build the benchmarks" ON)

if(EMSCRIPTEN)
  set(SKY_WEB ON)
else()
  set(SKY_WEB OFF)
endif()

include(cmake/Sanitizers.cmake)  # SKY_SANITIZE, SKY_FUZZ

set(SKY_DEPS_DIR "${CMAKE_SOURCE_DIR}/deps" CACHE PATH "Unpacked source packages (scripts/bootstrap)")
include(cmake/Dependencies.cmake)
include(cmake/Hpdf.cmake OPTIONAL)  # libharu (PDF) and zlib

# ---- the core: pure C++17, no GL, no Emscripten, no files ----
file(GLOB_RECURSE SKY_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/core/*.cpp)
add_library(skycore STATIC ${SKY_CORE_SOURCES})
target_include_directories(skycore PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(skycore PUBLIC sky::eigen sky::openmesh sky::tinygltf sky::json sky::clipper)
target_compile_definitions(skycore PUBLIC SKY_VERSION="${PROJECT_VERSION}")
# The pieces stage never reads errno after a math function nor traps on a floating-point exception: so told,
# the compiler puts the loft's normals (square roots, divisions) on vector registers, with the same results.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/strips.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
if(TARGET sky::hpdf)
  target_link_libraries(skycore PUBLIC sky::hpdf)
endif()
if(NOT SKY_WEB)
  target_compile_options(skycore PRIVATE -Wall -Wextra -Wno-unused-parameter)
  # Natively the pieces stage lofts and measures on threads (src/core/parallel.h); the wasm build has none.
  set(THREADS_PREFER_PTHREAD_FLAG ON)
  find_package(Threads REQUIRED)
  target_link_libraries(skycore PUBLIC Threads::Threads)
endif()

# ---- the command-line tool ----
file(GLOB SKY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(skylantern ${SKY_CLI_SOURCES})
target_link_libraries(skylantern PRIVATE skycore sky::cli11)
if(SKY_WEB)
  # The same CLI for node: real files through NODERAWFS; CLI11 reports bad arguments by exception, so this
  # one target is built with catching enabled (the core never throws across its API: errors are values).
  target_compile_options(skylantern PRIVATE -fexceptions)
  target_link_options(skylantern PRIVATE -fexceptions -sNODERAWFS=1 -sENVIRONMENT=node -sALLOW_MEMORY_GROWTH=1
    -sMAXIMUM_MEMORY=4GB -sEXIT_RUNTIME=1 -sTOTAL_STACK=5MB)
  set_target_properties(skylantern PROPERTIES SUFFIX ".js")
  # Emscripten's output is CommonJS; the project's package.json says "module" (for the browser tests), so the
  # build folder declares its own type for `node build/web/skylantern.js`.
  file(WRITE ${CMAKE_BINARY_DIR}/package.json "{\"type\": \"commonjs\"}\n")
endif()

if(SKY_WEB)
  foreach(part wasm_bindings src/app web)
    if(EXISTS ${CMAKE_SOURCE_DIR}/${part}/CMakeLists.txt)
      add_subdirectory(${part})
    endif()
  endforeach()
endif()

if(SKY_BUILD_TESTS AND NOT SKY_WEB)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SKY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SKY_BUILD_BENCH AND NOT SKY_WEB AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
