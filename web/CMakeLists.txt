# The page: copies web/* (the shell) and public/ (assets the project generates, e.g. public/models/*.obj)
# next to skylantern_app.js, so that `scripts/serve build/web` serves the whole app. Runs on every build,
# copying only what changed; a new file in public/ re-runs the configure step through the glob.
file(GLOB SKY_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.html ${CMAKE_CURRENT_SOURCE_DIR}/*.js
  ${CMAKE_CURRENT_SOURCE_DIR}/*.css)
set(SKY_PUBLIC_DIR ${CMAKE_SOURCE_DIR}/public)
file(GLOB_RECURSE SKY_PUBLIC_FILES CONFIGURE_DEPENDS ${SKY_PUBLIC_DIR}/*)
set(SKY_COPY_PUBLIC)
if(SKY_PUBLIC_FILES)
  set(SKY_COPY_PUBLIC COMMAND ${CMAKE_COMMAND} -E copy_directory ${SKY_PUBLIC_DIR} ${CMAKE_BINARY_DIR})
endif()
add_custom_target(skylantern_page ALL
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SKY_WEB_FILES} ${CMAKE_BINARY_DIR}
  ${SKY_COPY_PUBLIC}
  COMMENT "Copying the page and public/ into ${CMAKE_BINARY_DIR}"
  VERBATIM)

# fflate (the zip of every output file), pinned in package.json and vendored from node_modules: the page
# loads nothing from another host.
set(SKY_FFLATE ${CMAKE_SOURCE_DIR}/node_modules/fflate/umd/index.js)
if(EXISTS ${SKY_FFLATE})
  add_custom_target(skylantern_fflate ALL
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SKY_FFLATE} ${CMAKE_BINARY_DIR}/fflate.js
    COMMENT "Vendoring fflate into ${CMAKE_BINARY_DIR}"
    VERBATIM)
else()
  message(WARNING "node_modules/fflate is missing (run npm ci): the page's zip export will not work")
endif()

# The samples designed at build time with the worker's own module (web/make_sample_designs.mjs), so a first
# visit shows a finished lantern at once; the worker designs it again in the background for its caches.
find_program(SKY_NODE node NO_CMAKE_FIND_ROOT_PATH)
if(SKY_NODE AND EXISTS ${SKY_FFLATE})
  set(SKY_SAMPLE_NAMES classic)
  set(SKY_SAMPLE_DESIGNS)
  foreach(name ${SKY_SAMPLE_NAMES})
    list(APPEND SKY_SAMPLE_DESIGNS ${CMAKE_BINARY_DIR}/samples/${name}.design ${CMAKE_BINARY_DIR}/samples/${name}.files)
  endforeach()
  add_custom_command(OUTPUT ${SKY_SAMPLE_DESIGNS}
    COMMAND ${SKY_NODE} --no-experimental-fetch ${CMAKE_CURRENT_SOURCE_DIR}/make_sample_designs.mjs
      ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/samples ${SKY_SAMPLE_NAMES}
    DEPENDS skylantern_core skylantern_fflate ${CMAKE_CURRENT_SOURCE_DIR}/make_sample_designs.mjs
    COMMENT "Designing the samples for the page (${SKY_SAMPLE_NAMES})"
    VERBATIM)
  add_custom_target(skylantern_sample_designs ALL DEPENDS ${SKY_SAMPLE_DESIGNS})
else()
  message(WARNING "node or node_modules/fflate is missing: the page designs its sample at start-up instead")
endif()
