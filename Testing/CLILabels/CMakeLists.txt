# End-to-end tests of issue 8 (branch tables, --label all, many objects,
# --min-length, --reference-axis): they write phantom label maps and run the
# real tubevote binary. Added from Applications/CMakeLists.txt (needs the
# tubevote target), like Testing/CLI.
if(NOT TubeVote_BUILD_TESTING OR NOT TARGET tubevote)
  return()
endif()
find_package(nlohmann_json REQUIRED)
add_executable(tvLabelsCLITest tvLabelsCLITest.cxx)
target_link_libraries(tvLabelsCLITest PRIVATE TubeVoteIO TubeVoteTesting TubeVoteCommandRunner nlohmann_json::nlohmann_json
  ${ITK_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_definitions(tvLabelsCLITest PRIVATE
  TUBEVOTE_EXECUTABLE="$<TARGET_FILE:tubevote>"
  TUBEVOTE_LABELS_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(tvLabelsCLITest tubevote)
gtest_discover_tests(tvLabelsCLITest
  TEST_PREFIX "CLILabels."
  DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 300 LABELS "cli")
