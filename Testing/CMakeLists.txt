# Test support: analytic phantoms (canal surfaces with a known centerline and
# radius) and graph metrics, shared by tests, benchmarks and examples.
file(GLOB testing_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Phantoms/src/*.cxx)
add_library(TubeVoteTesting STATIC ${testing_sources})
target_include_directories(TubeVoteTesting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Phantoms/include)
target_link_libraries(TubeVoteTesting PUBLIC TubeVoteGraph TubeVoteCore ${ITK_LIBRARIES})
add_subdirectory(Phantoms/test)

if(TubeVote_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/CMakeLists.txt)
  add_subdirectory(Benchmarks)
endif()

# tvMakePhantom: phantoms as files (demo, end-to-end tests, benchmarks).
find_package(CLI11 REQUIRED)
add_executable(tvMakePhantom Tools/tvMakePhantom.cxx)
target_link_libraries(tvMakePhantom PRIVATE TubeVoteTesting CLI11::CLI11 ${ITK_LIBRARIES})

# Validation on real data (../shared/data; skipped when absent). Needs the
# tubevote application and the IO module, which are added after Testing/
# (so `if(TARGET tubevote)` would be false here): guard on the option.
if(TubeVote_BUILD_APPLICATIONS AND TubeVote_BUILD_TESTING)
  add_subdirectory(Validation)
endif()
