# End-to-end tests of the HTML report (issue 23): `tubevote report` and
# `centerline --report` on the bundled sample, the page loaded in Debian's
# headless Chromium (report_browser_check.py: WebGL pixels in the radius
# colours where the graph projects, one table row per branch, no console
# error; a screenshot of each page is kept in the work folders below).
# Added from Applications/CMakeLists.txt, like Testing/CLI.
if(NOT TubeVote_BUILD_TESTING OR NOT TARGET tubevote OR NOT TARGET TubeVoteReport OR NOT TARGET tvMakePhantom)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(_sample ${PROJECT_SOURCE_DIR}/Examples/Data/partial-scan-tree.off)
foreach(_mode sample missing errors labels)
  if(_mode STREQUAL "sample")
    set(_name Report.SampleInChromium)
  elseif(_mode STREQUAL "missing")
    set(_name Report.MissingInputInChromium)
  elseif(_mode STREQUAL "labels")
    set(_name Report.LabelAllMaskInChromium)
  else()
    set(_name Report.BadRunFolders)
  endif()
  add_test(NAME ${_name}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh ${_mode} $<TARGET_FILE:tubevote> ${_sample}
      ${CMAKE_CURRENT_BINARY_DIR}/${_mode} $<TARGET_FILE:tvMakePhantom>)
  set_tests_properties(${_name} PROPERTIES TIMEOUT 300 LABELS "report" FAIL_REGULAR_EXPRESSION "FAIL:")
endforeach()
