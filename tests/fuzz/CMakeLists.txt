# libFuzzer targets (SKY_FUZZ=ON, clang): one per reader, and the whole pipeline on small meshes.
# scripts/fuzz builds them in build/h-fuzz, seeds a corpus from ../shared/testdata and tests/fuzz/seeds, and
# runs them. The reader targets link only what they exercise (io/, intake, mesh), so they are ready to run
# long before the whole core has compiled.
file(GLOB SKY_FUZZ_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/core/io/*.cpp)
add_library(skyfuzz_io STATIC ${SKY_FUZZ_IO_SOURCES} ${CMAKE_SOURCE_DIR}/src/core/intake.cpp
  ${CMAKE_SOURCE_DIR}/src/core/mesh.cpp)
target_include_directories(skyfuzz_io PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(skyfuzz_io PUBLIC sky::eigen sky::tinygltf sky::json)
foreach(format obj stl ply off gltf)
  add_executable(fuzz_${format} ${CMAKE_CURRENT_SOURCE_DIR}/read_fuzz.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE SKY_FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_${format} PRIVATE skyfuzz_io)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_pipeline ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_fuzz.cpp)
target_include_directories(fuzz_pipeline PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # "fuzz/pipeline_params.h"
target_link_libraries(fuzz_pipeline PRIVATE skycore)
target_link_options(fuzz_pipeline PRIVATE -fsanitize=fuzzer)
# Not a fuzz target: scripts/fuzz runs it to make the pipeline's small seeds from ../shared/testdata.
add_executable(fuzz_seed_mesh ${CMAKE_CURRENT_SOURCE_DIR}/seed_mesh.cpp)
target_link_libraries(fuzz_seed_mesh PRIVATE skycore)
