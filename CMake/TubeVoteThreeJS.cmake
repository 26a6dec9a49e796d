# three.js for the HTML report (Modules/Report): fetched from the npm
# registry into the build tree at configure time, checked against its
# integrity hash, and unpacked. The report inlines build/three.module.min.js
# and examples/jsm/controls/OrbitControls.js (MIT licence, recorded in the
# page and in Documentation/Report.md).
#
#   TubeVote_THREE_TARBALL   a local three-<version>.tgz instead of npm
#                            (offline builds; the hash is checked the same)
# Sets TubeVote_THREE_DIR (the unpacked "package" folder) and
# TubeVote_THREE_VERSION. Fails with a message when the tarball cannot be
# had: no report is built without its renderer.
set(TubeVote_THREE_VERSION 0.170.0)
# npm's "integrity" of three@0.170.0 (sha512-FQK+LEpYc0fBD+J8g6oSEy...),
# as hex.
set(_tv_three_sha512
  1502be2c4a587347c10fe27c83aa12132c8dce3a7e43b2acd42e7af1659aa0c44b5be4e434d5a67a759e1a0263575d3919dfa9ff6aa5d5972362f3623d9061b9)
set(TubeVote_THREE_TARBALL "" CACHE FILEPATH
  "three-${TubeVote_THREE_VERSION}.tgz to use instead of fetching it with npm (checked against its hash)")

set(_tv_three_root ${CMAKE_BINARY_DIR}/_deps/three-${TubeVote_THREE_VERSION})
set(_tv_three_tgz ${_tv_three_root}/three-${TubeVote_THREE_VERSION}.tgz)
set(TubeVote_THREE_DIR ${_tv_three_root}/package)

function(_tv_three_fail why)
  message(FATAL_ERROR "TubeVote report: cannot get three.js ${TubeVote_THREE_VERSION} from the npm registry: ${why}\n"
    "The HTML report (tubevote report) inlines it. Either make the npm registry reachable (npm, Debian package "
    "npm), or give -DTubeVote_THREE_TARBALL=/path/three-${TubeVote_THREE_VERSION}.tgz, or build without the "
    "report: -DTubeVote_BUILD_REPORT=OFF.")
endfunction()

if(NOT EXISTS ${TubeVote_THREE_DIR}/build/three.module.min.js)
  file(MAKE_DIRECTORY ${_tv_three_root})
  if(TubeVote_THREE_TARBALL)
    file(COPY_FILE ${TubeVote_THREE_TARBALL} ${_tv_three_tgz} RESULT _tv_copy)
    if(_tv_copy)
      _tv_three_fail("cannot copy ${TubeVote_THREE_TARBALL}: ${_tv_copy}")
    endif()
  else()
    find_program(TubeVote_NPM npm)
    if(NOT TubeVote_NPM)
      _tv_three_fail("npm is not installed")
    endif()
    message(STATUS "TubeVote report: npm pack three@${TubeVote_THREE_VERSION}")
    execute_process(COMMAND ${TubeVote_NPM} pack three@${TubeVote_THREE_VERSION} --silent
      WORKING_DIRECTORY ${_tv_three_root} RESULT_VARIABLE _tv_npm OUTPUT_VARIABLE _tv_npm_out ERROR_VARIABLE _tv_npm_err
      TIMEOUT 300)
    if(NOT _tv_npm EQUAL 0 OR NOT EXISTS ${_tv_three_tgz})
      _tv_three_fail("npm pack failed (${_tv_npm}): ${_tv_npm_err}")
    endif()
  endif()
  file(SHA512 ${_tv_three_tgz} _tv_hash)
  if(NOT _tv_hash STREQUAL _tv_three_sha512)
    file(REMOVE ${_tv_three_tgz})
    _tv_three_fail("the tarball's SHA-512 is ${_tv_hash}, expected ${_tv_three_sha512}")
  endif()
  file(ARCHIVE_EXTRACT INPUT ${_tv_three_tgz} DESTINATION ${_tv_three_root}
    PATTERNS package/build/three.module.min.js package/examples/jsm/controls/OrbitControls.js package/LICENSE
    package/package.json)
  if(NOT EXISTS ${TubeVote_THREE_DIR}/build/three.module.min.js)
    _tv_three_fail("the tarball holds no build/three.module.min.js")
  endif()
endif()
