# libharu (vector PDF output) as sky::hpdf on both builds.
# Native: Debian's libhpdf-dev (shared library + headers in /usr/include).
# Emscripten: libharu and zlib compiled from the source packages that scripts/bootstrap unpacks into deps/,
# without PNG support (the exporter draws only vectors and text), because no emscripten port can be used here.

if(SKY_WEB)
  set(SKY_HPDF_SRC ${SKY_DEPS_DIR}/libharu)
  set(SKY_ZLIB_SRC ${SKY_DEPS_DIR}/zlib)
  if(NOT EXISTS ${SKY_HPDF_SRC}/src/hpdf_doc.c OR NOT EXISTS ${SKY_ZLIB_SRC}/deflate.c)
    message(FATAL_ERROR "libharu or zlib sources missing in ${SKY_DEPS_DIR}: run scripts/bootstrap")
  endif()

  # zlib: the library sources only (not the examples, gz* file I/O is harmless but unused).
  file(GLOB SKY_ZLIB_SOURCES ${SKY_ZLIB_SRC}/*.c)
  add_library(sky_zlib STATIC ${SKY_ZLIB_SOURCES})
  target_include_directories(sky_zlib SYSTEM PUBLIC ${SKY_ZLIB_SRC})
  target_compile_options(sky_zlib PRIVATE -w)

  # libharu needs a configured hpdf_config.h; write the few facts it asks for into the build tree.
  set(SKY_HPDF_CONFIG_DIR ${CMAKE_BINARY_DIR}/third_party/hpdf)
  file(MAKE_DIRECTORY ${SKY_HPDF_CONFIG_DIR})
  file(WRITE ${SKY_HPDF_CONFIG_DIR}/hpdf_config.h
    "#ifndef _INCLUDE_HPDF_CONFIG_H\n#define _INCLUDE_HPDF_CONFIG_H 1\n"
    "#define LIBHPDF_HAVE_INTTYPES_H 1\n#define LIBHPDF_HAVE_MEMORY_H 1\n#define LIBHPDF_HAVE_STDINT_H 1\n"
    "#define LIBHPDF_HAVE_STDLIB_H 1\n#define LIBHPDF_HAVE_STRINGS_H 1\n#define LIBHPDF_HAVE_STRING_H 1\n"
    "#define LIBHPDF_HAVE_SYS_STAT_H 1\n#define LIBHPDF_HAVE_SYS_TYPES_H 1\n#define LIBHPDF_HAVE_UNISTD_H 1\n"
    "#define LIBHPDF_HAVE_LIBZ 1\n#define LIBHPDF_HAVE_NOPNGLIB 1\n#define HPDF_NOPNGLIB 1\n"
    "#define LIBHPDF_STDC_HEADERS 1\n#endif\n")

  file(GLOB SKY_HPDF_SOURCES ${SKY_HPDF_SRC}/src/*.c)
  add_library(sky_hpdf STATIC ${SKY_HPDF_SOURCES})
  target_include_directories(sky_hpdf SYSTEM PUBLIC ${SKY_HPDF_CONFIG_DIR} ${SKY_HPDF_SRC}/include)
  target_compile_definitions(sky_hpdf PUBLIC HPDF_NOPNGLIB LIBHPDF_HAVE_NOPNGLIB)
  target_compile_options(sky_hpdf PRIVATE -w)
  target_link_libraries(sky_hpdf PUBLIC sky_zlib)
  add_library(sky::hpdf ALIAS sky_hpdf)
else()
  find_library(SKY_HPDF_LIBRARY NAMES hpdf PATHS /usr/lib/x86_64-linux-gnu)
  find_path(SKY_HPDF_INCLUDE hpdf.h PATHS /usr/include)
  if(SKY_HPDF_LIBRARY AND SKY_HPDF_INCLUDE)
    add_library(sky::hpdf INTERFACE IMPORTED)
    target_include_directories(sky::hpdf INTERFACE ${SKY_HPDF_INCLUDE})
    target_link_libraries(sky::hpdf INTERFACE ${SKY_HPDF_LIBRARY})
  else()
    message(FATAL_ERROR "libharu not found (Debian package libhpdf-dev): run scripts/bootstrap")
  endif()
endif()
