# End-to-end tests of `tubevote centerline` (issues 4 and 6): they run the
# real binary (through RunCommand, Testing/Tools, so a hang is killed at its
# timeout and fails instead of blocking) on the bad-input corpus in
# Testing/Data/bad and on phantoms made by tvMakePhantom.
#
# Added from Applications/CMakeLists.txt, not from Testing/CMakeLists.txt:
# the top-level CMakeLists adds Testing before Applications, so the tubevote
# target (and VTK) do not exist yet when Testing/ is processed.
if(NOT TubeVote_BUILD_TESTING OR NOT TARGET tubevote OR NOT TARGET tvMakePhantom)
  return()
endif()
find_package(nlohmann_json REQUIRED)

add_executable(tvCenterlineCLITest tvCenterlineCLITest.cxx)
target_link_libraries(tvCenterlineCLITest PRIVATE TubeVoteIO TubeVoteTesting TubeVoteCommandRunner
  nlohmann_json::nlohmann_json ${VTK_LIBRARIES} ${ITK_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_definitions(tvCenterlineCLITest PRIVATE
  TUBEVOTE_EXECUTABLE="$<TARGET_FILE:tubevote>"
  TVMAKEPHANTOM_EXECUTABLE="$<TARGET_FILE:tvMakePhantom>"
  TUBEVOTE_VERSION_STRING="${PROJECT_VERSION}"
  TUBEVOTE_BAD_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../Data/bad"
  TUBEVOTE_CLI_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(tvCenterlineCLITest tubevote tvMakePhantom)
gtest_discover_tests(tvCenterlineCLITest
  TEST_PREFIX "CLI."
  DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 300 LABELS "cli")

# The foreground box that the command line crops a volume to
# (ForegroundBoundingRegion, tvForegroundRule.h in Modules/Pipeline),
# unit-tested directly.
add_executable(tvForegroundBoxTest tvForegroundBoxTest.cxx)
target_link_libraries(tvForegroundBoxTest PRIVATE TubeVotePipeline TubeVoteGraph ${ITK_LIBRARIES} GTest::gtest GTest::gtest_main)
gtest_discover_tests(tvForegroundBoxTest
  TEST_PREFIX "CLI."
  DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 120 LABELS "cli")

# Issue 21: the command line's graph equals RunPipeline's on the same input.
add_executable(tvPipelineCLITest tvPipelineCLITest.cxx)
target_link_libraries(tvPipelineCLITest PRIVATE TubeVotePipeline TubeVoteIO TubeVoteTesting TubeVoteCommandRunner
  ${ITK_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_definitions(tvPipelineCLITest PRIVATE
  TUBEVOTE_EXECUTABLE="$<TARGET_FILE:tubevote>"
  TVMAKEPHANTOM_EXECUTABLE="$<TARGET_FILE:tvMakePhantom>"
  TUBEVOTE_SAMPLE_MESH="${PROJECT_SOURCE_DIR}/Examples/Data/partial-scan-tree.off"
  TUBEVOTE_PIPELINE_CLI_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/pipeline-work")
add_dependencies(tvPipelineCLITest tubevote tvMakePhantom)
gtest_discover_tests(tvPipelineCLITest
  TEST_PREFIX "CLI."
  DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 300 LABELS "cli")

# Issue 22, points 4 and 6 (ii): the output folder is one run's after
# concurrent, killed and failed runs; 20 parallel runs give one run's graph.
add_executable(tvOutputFolderCLITest tvOutputFolderCLITest.cxx)
target_link_libraries(tvOutputFolderCLITest PRIVATE TubeVoteIO TubeVoteCommandRunner nlohmann_json::nlohmann_json
  ${VTK_LIBRARIES} ${ITK_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_definitions(tvOutputFolderCLITest PRIVATE
  TUBEVOTE_EXECUTABLE="$<TARGET_FILE:tubevote>"
  TUBEVOTE_VERSION_STRING="${PROJECT_VERSION}"
  TUBEVOTE_SAMPLE_MESH="${PROJECT_SOURCE_DIR}/Examples/Data/partial-scan-tree.off"
  TUBEVOTE_BAD_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../Data/bad"
  TUBEVOTE_FOLDER_CLI_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/folder-work")
add_dependencies(tvOutputFolderCLITest tubevote)
gtest_discover_tests(tvOutputFolderCLITest
  TEST_PREFIX "CLI."
  DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 300 LABELS "cli")
