# Test support: analytic phantoms (canal surfaces with a known centerline and
# radius) and graph metrics, shared by tests, benchmarks and examples.
file(GLOB testing_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Phantoms/src/*.cxx)
add_library(TubeVoteTesting STATIC ${testing_sources})
target_include_directories(TubeVoteTesting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Phantoms/include)
target_link_libraries(TubeVoteTesting PUBLIC TubeVoteGraph TubeVoteCore ${ITK_LIBRARIES})
add_subdirectory(Phantoms/test)

# RunCommand: runs a program (the tubevote executable, tvMakePhantom, the
# Slicer wrapper) from a test, without a shell, with a timeout; shared by
# the end-to-end tests (CLI/, CLILabels/, Slicer/, Validation/).
add_library(TubeVoteCommandRunner STATIC Tools/src/tvCommandRunner.cxx)
target_include_directories(TubeVoteCommandRunner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Tools/include)
add_subdirectory(Tools/test)

if(TubeVote_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/CMakeLists.txt)
  add_subdirectory(Benchmarks)
endif()

# tvMakePhantom: phantoms as files (demo, end-to-end tests, benchmarks).
find_package(CLI11 REQUIRED)
add_executable(tvMakePhantom Tools/tvMakePhantom.cxx)
target_link_libraries(tvMakePhantom PRIVATE TubeVoteTesting CLI11::CLI11 ${ITK_LIBRARIES})

# tvTreeBench: vessel-tree phantoms as files, and the score of a tubevote
# centerline.json on them. Reads the graph with the IO module (added after
# Testing/, hence the guard on the option and VTK found here for its link
# interface, as in Validation/).
if(TubeVote_BUILD_APPLICATIONS)
  find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel IOCore IOXML IOLegacy
    IOPLY IOGeometry FiltersCore)
  find_package(nlohmann_json REQUIRED)
  add_executable(tvTreeBench Tools/tvTreeBench.cxx)
  find_package(ZLIB REQUIRED) # the log phantom: gzip NRRD written slab by slab
  target_link_libraries(tvTreeBench PRIVATE TubeVoteTesting TubeVoteIO nlohmann_json::nlohmann_json CLI11::CLI11 ZLIB::ZLIB
    ${ITK_LIBRARIES})
endif()

# Validation on real data (../shared/data; skipped when absent). Needs the
# tubevote application and the IO module, which are added after Testing/
# (so `if(TARGET tubevote)` would be false here): guard on the option.
if(TubeVote_BUILD_APPLICATIONS AND TubeVote_BUILD_TESTING)
  add_subdirectory(Validation)
endif()
