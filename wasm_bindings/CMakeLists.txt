# The embind layer: the page API (window.skylantern, DESIGN.md "Browser") that shell.js calls. An OBJECT
# library, so the EMSCRIPTEN_BINDINGS registrations reach the link even though no C++ code calls them.
add_library(sky_bindings OBJECT page_api.cpp)
target_include_directories(sky_bindings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sky_bindings PUBLIC skycore)
target_link_options(sky_bindings INTERFACE --bind)
