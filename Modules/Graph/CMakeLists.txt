# TubeVoteGraph: the centerline graph, its geodesic extraction and clean-up.
file(GLOB graph_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
add_library(TubeVoteGraph ${graph_sources})
add_library(TubeVote::Graph ALIAS TubeVoteGraph)
target_include_directories(TubeVoteGraph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/TubeVote>)
target_link_libraries(TubeVoteGraph PUBLIC TubeVoteCore ${ITK_LIBRARIES})
add_subdirectory(test)
