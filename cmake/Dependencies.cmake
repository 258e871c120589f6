# Dependency targets with one name on both builds (sky::eigen, sky::openmesh, ...).
# Native: Debian's packages. Emscripten: the same libraries compiled from Debian's source packages, which
# scripts/bootstrap unpacks into deps/ (never -I/usr/include under em++: host headers shadow the sysroot).

find_package(Eigen3 3.4 REQUIRED NO_MODULE PATHS /usr/share/eigen3/cmake NO_CMAKE_FIND_ROOT_PATH)
add_library(sky::eigen INTERFACE IMPORTED)
if(SKY_WEB)
  # Eigen's imported target points at /usr/include/eigen3, which is fine: it holds only Eigen.
  target_include_directories(sky::eigen INTERFACE ${EIGEN3_INCLUDE_DIRS})
else()
  target_link_libraries(sky::eigen INTERFACE Eigen3::Eigen)
endif()

# Header-only dependencies copied into a build-tree include folder (for em++, whose sysroot must not see
# /usr/include; natively the same copy keeps both builds alike).
set(SKY_THIRD_INCLUDE ${CMAKE_BINARY_DIR}/third_party/include)
file(MAKE_DIRECTORY ${SKY_THIRD_INCLUDE})
file(COPY /usr/include/tiny_gltf.h DESTINATION ${SKY_THIRD_INCLUDE})
file(COPY /usr/include/nlohmann DESTINATION ${SKY_THIRD_INCLUDE})
file(COPY /usr/include/CLI DESTINATION ${SKY_THIRD_INCLUDE})

add_library(sky::json INTERFACE IMPORTED)
target_include_directories(sky::json INTERFACE ${SKY_THIRD_INCLUDE})
add_library(sky::cli11 INTERFACE IMPORTED)
target_include_directories(sky::cli11 INTERFACE ${SKY_THIRD_INCLUDE})
# Every translation unit that includes tiny_gltf.h must see the same defines.
add_library(sky::tinygltf INTERFACE IMPORTED)
target_include_directories(sky::tinygltf INTERFACE ${SKY_THIRD_INCLUDE})
target_compile_definitions(sky::tinygltf INTERFACE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE
  TINYGLTF_NO_EXTERNAL_IMAGE TINYGLTF_NOEXCEPTION TINYGLTF_USE_CPP14 JSON_NOEXCEPTION)

# Clipper 6.4 (polygon operations): one source file, compiled from the source package on both builds.
set(SKY_CLIPPER_DIR ${SKY_DEPS_DIR}/polyclipping/cpp)
if(NOT EXISTS ${SKY_CLIPPER_DIR}/clipper.cpp)
  message(FATAL_ERROR "Clipper sources missing in ${SKY_CLIPPER_DIR}: run scripts/bootstrap")
endif()
add_library(sky_clipper STATIC ${SKY_CLIPPER_DIR}/clipper.cpp)
target_include_directories(sky_clipper SYSTEM PUBLIC ${SKY_CLIPPER_DIR})
set_target_properties(sky_clipper PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(sky::clipper ALIAS sky_clipper)

# OpenMesh: Debian's shared libraries natively; Core + the Decimater compiled from source for the web.
if(SKY_WEB)
  set(SKY_OPENMESH_SRC ${SKY_DEPS_DIR}/openmesh/src)
  if(NOT EXISTS ${SKY_OPENMESH_SRC}/OpenMesh/Core)
    message(FATAL_ERROR "OpenMesh sources missing in ${SKY_OPENMESH_SRC}: run scripts/bootstrap")
  endif()
  file(GLOB_RECURSE SKY_OPENMESH_SOURCES ${SKY_OPENMESH_SRC}/OpenMesh/Core/*.cc)
  list(APPEND SKY_OPENMESH_SOURCES ${SKY_OPENMESH_SRC}/OpenMesh/Tools/Decimater/Observer.cc)
  add_library(sky_openmesh STATIC ${SKY_OPENMESH_SOURCES})
  target_include_directories(sky_openmesh SYSTEM PUBLIC ${SKY_OPENMESH_SRC})
  target_compile_definitions(sky_openmesh PUBLIC OM_STATIC_BUILD _USE_MATH_DEFINES)
  target_compile_options(sky_openmesh PRIVATE -w)
  add_library(sky::openmesh ALIAS sky_openmesh)
else()
  find_library(OPENMESH_CORE OpenMeshCore REQUIRED)
  find_library(OPENMESH_TOOLS OpenMeshTools REQUIRED)
  find_path(OPENMESH_INCLUDE OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh REQUIRED)
  add_library(sky::openmesh INTERFACE IMPORTED)
  target_include_directories(sky::openmesh INTERFACE ${OPENMESH_INCLUDE})
  target_link_libraries(sky::openmesh INTERFACE ${OPENMESH_TOOLS} ${OPENMESH_CORE})
  target_compile_definitions(sky::openmesh INTERFACE _USE_MATH_DEFINES)
endif()

if(SKY_WEB)
  # Dear ImGui 1.86 with its GLFW + OpenGL3 backends (WebGL2 through GLFW's JS library).
  set(SKY_IMGUI_DIR ${SKY_DEPS_DIR}/imgui)
  add_library(sky_imgui STATIC ${SKY_IMGUI_DIR}/imgui.cpp ${SKY_IMGUI_DIR}/imgui_draw.cpp
    ${SKY_IMGUI_DIR}/imgui_tables.cpp ${SKY_IMGUI_DIR}/imgui_widgets.cpp
    ${SKY_IMGUI_DIR}/backends/imgui_impl_glfw.cpp ${SKY_IMGUI_DIR}/backends/imgui_impl_opengl3.cpp)
  target_include_directories(sky_imgui SYSTEM PUBLIC ${SKY_IMGUI_DIR} ${SKY_IMGUI_DIR}/backends)
  # 32-bit draw-list indices: the OpenGL ES 3 backend (WebGL2) has no base-vertex draws, so with ImGui's default
  # 16-bit indices a window with more than 65535 vertices (the flattened pieces of a many-piece model) wraps
  # round and draws garbage triangles. WebGL2 takes UNSIGNED_INT indices.
  target_compile_definitions(sky_imgui PUBLIC IMGUI_IMPL_OPENGL_ES3 ImDrawIdx=ImU32)
  target_compile_options(sky_imgui PUBLIC -sUSE_GLFW=3)
  target_link_options(sky_imgui PUBLIC -sUSE_GLFW=3 -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2)
  add_library(sky::imgui ALIAS sky_imgui)
endif()
