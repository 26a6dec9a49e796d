# TubeVoteCore: oriented points, digital rays, accumulation and confidence.
# Header-only templates (ITK, and nanoflann for nearest neighbours).
find_package(nanoflann REQUIRED)
add_library(TubeVoteCore INTERFACE)
add_library(TubeVote::Core ALIAS TubeVoteCore)
target_include_directories(TubeVoteCore INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/TubeVote>)
target_link_libraries(TubeVoteCore INTERFACE ${ITK_LIBRARIES} nanoflann::nanoflann)
add_subdirectory(test)
