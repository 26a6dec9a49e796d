# The tubevote command line: CLI11 over the TubeVote filters and IO.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
configure_file(tvVersion.h.in ${CMAKE_CURRENT_BINARY_DIR}/tvVersion.h @ONLY)
file(GLOB tubevote_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cxx)
add_executable(tubevote ${tubevote_sources})
target_include_directories(tubevote PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tubevote PRIVATE TubeVoteIO TubeVoteGraph TubeVoteSources TubeVoteCore
  CLI11::CLI11 nlohmann_json::nlohmann_json ${VTK_LIBRARIES} ${ITK_LIBRARIES})
vtk_module_autoinit(TARGETS tubevote MODULES ${VTK_LIBRARIES})
# tvHeadless.cxx checks the X display itself (VTK's X11 render window aborts without one).
find_package(X11 REQUIRED)
target_link_libraries(tubevote PRIVATE X11::X11)
# Rendering tests (Testing/Render): added here, where VTK is known.
if(TubeVote_BUILD_TESTING AND EXISTS ${PROJECT_SOURCE_DIR}/Testing/Render/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/Testing/Render ${CMAKE_BINARY_DIR}/Testing/Render)
endif()
install(TARGETS tubevote RUNTIME DESTINATION bin)
