# Benchmarks (Google Benchmark): each stage on real meshes from ../shared/testdata.
find_package(benchmark REQUIRED)
set(SKY_TESTDATA_DIR "${CMAKE_SOURCE_DIR}/../shared/testdata" CACHE PATH "The shared test meshes")
add_executable(stages_bench stages_bench.cpp)
target_link_libraries(stages_bench PRIVATE skycore benchmark::benchmark)
target_compile_definitions(stages_bench PRIVATE SKY_TESTDATA_DIR="${SKY_TESTDATA_DIR}")

# The shape stages called one by one (wall and CPU time per stage); also what callgrind profiles.
add_executable(shape_profile shape_profile.cpp)
target_link_libraries(shape_profile PRIVATE skycore)

# The pieces stage alone and by phase (issue 5's target: koala under 300 ms); also what callgrind profiles.
add_executable(pieces_profile pieces_profile.cpp)
target_link_libraries(pieces_profile PRIVATE skycore)
