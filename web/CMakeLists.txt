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
