# One GoogleTest executable per tests/*_test.cpp, each linked with the core; tests that read the shared
# meshes find them through SKY_TESTDATA_DIR and skip, with a message, when that folder is absent.
find_package(GTest REQUIRED)
include(GoogleTest)
set(SKY_TESTDATA_DIR "${CMAKE_SOURCE_DIR}/../shared/testdata" CACHE PATH "The shared test meshes")
file(GLOB SKY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_library(skytest_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/shapes.cpp)
target_link_libraries(skytest_support PUBLIC skycore GTest::gtest)
target_include_directories(skytest_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(skytest_support PUBLIC SKY_TESTDATA_DIR="${SKY_TESTDATA_DIR}"
  SKY_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SKY_BINARY_DIR="${CMAKE_BINARY_DIR}")
foreach(source ${SKY_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE skytest_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Command-line contract tests (shell scripts run against the built CLI, native and wasm).
file(GLOB SKY_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${SKY_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:skylantern> ${SKY_TESTDATA_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
