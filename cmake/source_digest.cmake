# Writes OUT, a header defining ROCKDEM_SOURCE_DIGEST: the first 12 hex digits
# of a SHA-256 over the paths and contents of the sources that compute
# results (src/ and app/). A run records it (src/io/build_identity.hpp), so
# that only the build that made a result reuses or continues it.
#   cmake -DSOURCE_DIR=... -DOUT=... -P cmake/source_digest.cmake
file(GLOB_RECURSE files RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/src/*" "${SOURCE_DIR}/app/*")
list(SORT files)
set(all "")
foreach(f IN LISTS files)
  file(SHA256 "${SOURCE_DIR}/${f}" h)
  string(APPEND all "${f} ${h}\n")
endforeach()
string(SHA256 digest "${all}")
string(SUBSTRING "${digest}" 0 12 digest)
set(text "// Written by cmake/source_digest.cmake at build time: do not edit.\n#define ROCKDEM_SOURCE_DIGEST \"${digest}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
# Rewritten only when it changes: what includes it is not rebuilt for nothing.
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
