if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tubevote/CMakeLists.txt)
  add_subdirectory(tubevote)
endif()

# End-to-end tests of the command line. Added here, not from Testing/: they
# need the tubevote target, and Testing/ is processed before Applications/.
if(TARGET tubevote AND TubeVote_BUILD_TESTING AND EXISTS ${PROJECT_SOURCE_DIR}/Testing/CLI/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/Testing/CLI ${PROJECT_BINARY_DIR}/Testing/CLI)
endif()
# End-to-end tests of the HTML report (tubevote report; headless Chromium).
if(TARGET tubevote AND TubeVote_BUILD_TESTING AND EXISTS ${PROJECT_SOURCE_DIR}/Testing/Report/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/Testing/Report ${PROJECT_BINARY_DIR}/Testing/Report)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Slicer/CMakeLists.txt)
  add_subdirectory(Slicer)
endif()
# Tests of the Slicer module description, the wrapper and the volume path
# (need the tubevote target, like Testing/CLI).
if(TARGET tubevote AND TubeVote_BUILD_TESTING AND EXISTS ${PROJECT_SOURCE_DIR}/Testing/Slicer/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/Testing/Slicer ${PROJECT_BINARY_DIR}/Testing/Slicer)
endif()
# End-to-end tests of issue 8 (branch tables, --label all, wood knots).
if(TARGET tubevote AND TubeVote_BUILD_TESTING AND EXISTS ${PROJECT_SOURCE_DIR}/Testing/CLILabels/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/Testing/CLILabels ${PROJECT_BINARY_DIR}/Testing/CLILabels)
endif()
