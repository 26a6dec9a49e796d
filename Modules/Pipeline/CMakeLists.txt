# TubeVotePipeline: the one run every front end calls (RunPipeline), its
# memory model and the r_max estimate. ITK only: no CLI11, VTK or JSON, no
# file reading or writing.
file(GLOB pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
add_library(TubeVotePipeline ${pipeline_sources})
add_library(TubeVote::Pipeline ALIAS TubeVotePipeline)
target_include_directories(TubeVotePipeline PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/TubeVote>)
target_link_libraries(TubeVotePipeline PUBLIC TubeVoteGraph TubeVoteSources TubeVoteCore ${ITK_LIBRARIES})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test)
  add_subdirectory(test)
endif()
