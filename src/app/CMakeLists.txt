# The web app: ImGui + GLFW on WebGL2, linked with the core and the page API bindings. Emits
# build/web/skylantern_app.js and .wasm next to the page that web/CMakeLists.txt copies there.
file(GLOB SKY_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(skylantern_app ${SKY_APP_SOURCES})
target_include_directories(skylantern_app PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(skylantern_app PRIVATE skycore sky_scene sky::imgui sky_bindings)
target_compile_options(skylantern_app PRIVATE -Wall -Wextra -Wno-unused-parameter)
# Exceptions stay disabled (errors are values); memory grows for large models; only the browser is a target.
# GL_TESTING only asks for preserveDrawingBuffer: the canvas keeps its pixels, so a frame draws just what
# changed (src/app/panel_damage.h). No WebGL extension is enabled when the context is made (the app uses
# WebGL 2's core only): emscripten would otherwise enable every one the browser offers, each costing Chromium
# two round trips to the GPU process (traced: 64 of them, ~120 ms of main() on a busy machine).
target_link_options(skylantern_app PRIVATE -sENVIRONMENT=web -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB
  -sEXIT_RUNTIME=0 -sGL_TESTING=1 -sGL_SUPPORT_AUTOMATIC_ENABLE_EXTENSIONS=0)
set_target_properties(skylantern_app PROPERTIES SUFFIX ".js" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
