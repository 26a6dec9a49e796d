# TubeVoteIO: mesh, point-cloud and graph file formats. The only module that
# uses VTK and JSON; the filters never include these headers.
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED) # tvNrrdOnGridWriter: parallel gzip of the maps
# Every src/*.cxx: the writers, tvMeshIO.cxx (the public mesh entry points
# and the choice of reader) and behind it one reader per mesh format,
# tvMeshReader<Format>.cxx, with their shared checks in
# tvMeshReaderCommon.cxx.
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
add_library(TubeVoteIO ${io_sources})
add_library(TubeVote::IO ALIAS TubeVoteIO)
target_include_directories(TubeVoteIO PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/TubeVote>)
target_link_libraries(TubeVoteIO PUBLIC TubeVotePipeline TubeVoteGraph TubeVoteSources ${ITK_LIBRARIES}
  PRIVATE ${TubeVote_VTK_IO_LIBRARIES} nlohmann_json::nlohmann_json ZLIB::ZLIB)
# tvRunRecord.cxx: the version in each run's record.
target_compile_definitions(TubeVoteIO PRIVATE TUBEVOTE_VERSION_STRING="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS TubeVoteIO MODULES ${TubeVote_VTK_IO_LIBRARIES})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test)
  add_subdirectory(test)
endif()
