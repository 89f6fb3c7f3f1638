# Regenerates build/gk_revision.cpp on every build (only rewritten when the revision changes),
# so every output records the git revision it was made with.
set(GK_REVISION_CPP ${CMAKE_BINARY_DIR}/gk_revision.cpp)
add_custom_target(gk_revision_stamp ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${GK_REVISION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/WriteRevision.cmake
  BYPRODUCTS ${GK_REVISION_CPP}
  COMMENT "Recording git revision")
