# The embind layer: the page API (window.skylantern, DESIGN.md "Browser") that shell.js calls. An OBJECT
# library, so the EMSCRIPTEN_BINDINGS registrations reach the link even though no C++ code calls them.
add_library(sky_bindings OBJECT page_api.cpp)
target_include_directories(sky_bindings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sky_bindings PUBLIC skycore)
target_link_options(sky_bindings INTERFACE --bind)

# The scene of a design (what the app draws), made in the worker and read in the UI module.
add_library(sky_scene STATIC design_scene.cpp)
target_include_directories(sky_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sky_scene PUBLIC skycore)

# The design worker's module: the core and DesignSession, no GL, MODULARIZE'd so web/worker.js creates it
# inside a Web Worker (build/web/skylantern_core.js and .wasm). The pipeline runs there, off the UI thread.
# Its memory grows up to 2 GB; past that an allocation aborts the module, the worker dies and the page says
# so and keeps its design (web/shell.js). Node is an environment too: the build designs the samples with it.
add_executable(skylantern_core worker_api.cpp)
target_link_libraries(skylantern_core PRIVATE skycore sky_scene)
target_link_options(skylantern_core PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createSkylanternCore
  -sENVIRONMENT=worker,node -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sABORTING_MALLOC=1)
set_target_properties(skylantern_core PROPERTIES SUFFIX ".js" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
