# Writes OUT, a header defining ROCKDEM_SOURCE_DIGEST: the first 12 hex digits
# of a SHA-256 over the paths and code of the sources that compute results
# (src/ and app/). A run records it (src/io/build_identity.hpp), so that only
# the build that made a result reuses or continues it. The code is what
# cmake/source_digest.py reads: comments and layout left out, so that an edit
# of a comment changes no build's identity. Without Python, the files' bytes
# (a comment's edit then gives another digest: runs made again, never wrongly
# reused).
#   cmake -DSOURCE_DIR=... -DOUT=... -P cmake/source_digest.cmake
find_program(ROCKDEM_PYTHON3 NAMES python3)
set(digest "")
if(ROCKDEM_PYTHON3)
  execute_process(
    COMMAND "${ROCKDEM_PYTHON3}" "${CMAKE_CURRENT_LIST_DIR}/source_digest.py" "${SOURCE_DIR}"
    OUTPUT_VARIABLE digest
    RESULT_VARIABLE failed
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(failed)
    message(FATAL_ERROR "cmake/source_digest.py failed (${failed}) on ${SOURCE_DIR}")
  endif()
else()
  file(GLOB_RECURSE files RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/src/*" "${SOURCE_DIR}/app/*")
  list(SORT files)
  set(all "")
  foreach(f IN LISTS files)
    file(SHA256 "${SOURCE_DIR}/${f}" h)
    string(APPEND all "${f} ${h}\n")
  endforeach()
  string(SHA256 digest "${all}")
  string(SUBSTRING "${digest}" 0 11 digest)
  set(digest "x${digest}")  # of the bytes: never equal to a digest of code (hex)
endif()
set(text "// Written by cmake/source_digest.cmake at build time: do not edit.\n#define ROCKDEM_SOURCE_DIGEST \"${digest}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
# Rewritten only when it changes: what includes it is not rebuilt for nothing.
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
