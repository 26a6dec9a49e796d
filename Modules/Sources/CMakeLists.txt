# TubeVoteSources: oriented points from meshes, point clouds and segmentations.
add_library(TubeVoteSources INTERFACE)
add_library(TubeVote::Sources ALIAS TubeVoteSources)
target_include_directories(TubeVoteSources INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/TubeVote>)
target_link_libraries(TubeVoteSources INTERFACE TubeVoteCore)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test)
  add_subdirectory(test)
endif()
