# The tubevote command line: CLI11 over the TubeVote pipeline (RunPipeline) and IO.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
configure_file(tvVersion.h.in ${CMAKE_CURRENT_BINARY_DIR}/tvVersion.h @ONLY)
# The pictures (`render`, `--png`) are drawn by a module of their own that
# tubevote loads on first use (tvRenderModule.h): the executable links VTK's
# file-format modules only, not OpenGL, X11 and MPI.
set(_render_sources tvRender.cxx tvHeadless.cxx tvRenderModuleEntry.cxx)
file(GLOB tubevote_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cxx)
foreach(_source IN LISTS _render_sources)
  list(REMOVE_ITEM tubevote_sources ${CMAKE_CURRENT_SOURCE_DIR}/${_source})
endforeach()
add_executable(tubevote ${tubevote_sources})
target_include_directories(tubevote PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tubevote PRIVATE TubeVotePipeline TubeVoteIO TubeVoteGraph TubeVoteSources TubeVoteCore
  CLI11::CLI11 nlohmann_json::nlohmann_json ${TubeVote_VTK_IO_LIBRARIES} ${ITK_LIBRARIES} ${CMAKE_DL_LIBS})
vtk_module_autoinit(TARGETS tubevote MODULES ${TubeVote_VTK_IO_LIBRARIES})
# tubevote report / centerline --report (Modules/Report).
if(TARGET TubeVoteReport)
  target_link_libraries(tubevote PRIVATE TubeVoteReport)
  target_compile_definitions(tubevote PRIVATE TUBEVOTE_WITH_REPORT)
endif()

# libtubevote-render.so in <build>/lib/tubevote, as in <prefix>/lib/tubevote:
# ../lib/tubevote from the executable either way.
add_library(tubevote-render MODULE ${_render_sources} tvRenderOptions.cxx)
set_target_properties(tubevote-render PROPERTIES
  OUTPUT_NAME tubevote-render
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/tubevote)
target_include_directories(tubevote-render PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tubevote-render PRIVATE TubeVotePipeline TubeVoteIO TubeVoteGraph TubeVoteSources TubeVoteCore
  ${VTK_LIBRARIES} ${ITK_LIBRARIES})
vtk_module_autoinit(TARGETS tubevote-render MODULES ${VTK_LIBRARIES})
# tvHeadless.cxx checks the X display itself (VTK's X11 render window aborts without one).
find_package(X11 REQUIRED)
target_link_libraries(tubevote-render PRIVATE X11::X11)
# tubevote loads it: building tubevote builds it.
add_dependencies(tubevote tubevote-render)
install(TARGETS tubevote-render LIBRARY DESTINATION lib/tubevote)
# Rendering tests (Testing/Render): added here, where VTK is known.
if(TubeVote_BUILD_TESTING AND EXISTS ${PROJECT_SOURCE_DIR}/Testing/Render/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/Testing/Render ${CMAKE_BINARY_DIR}/Testing/Render)
endif()
install(TARGETS tubevote RUNTIME DESTINATION bin)
