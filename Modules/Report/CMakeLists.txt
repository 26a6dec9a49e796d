# TubeVoteReport: the HTML report of a run (tubevote report, --report).
# Reads a run folder (JSON), makes the display surface (VTK decimation) and
# writes one self-contained page with three.js inlined (fetched from npm at
# configure time: CMake/TubeVoteThreeJS.cmake).
find_package(nlohmann_json REQUIRED)
include(${PROJECT_SOURCE_DIR}/CMake/TubeVoteThreeJS.cmake)

set(_res ${CMAKE_CURRENT_SOURCE_DIR}/resources)
set(_asset_files ${TubeVote_THREE_DIR}/build/three.module.min.js
  ${TubeVote_THREE_DIR}/examples/jsm/controls/OrbitControls.js
  ${_res}/report.html ${_res}/report.css ${_res}/report.js ${_res}/loader.js)
set(_assets_cxx ${CMAKE_CURRENT_BINARY_DIR}/tvReportAssets.cxx)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/threeVersion.txt "${TubeVote_THREE_VERSION}")
set(_asset_list ${CMAKE_CURRENT_BINARY_DIR}/assets.cmake)
file(WRITE ${_asset_list} "set(NAMES threeVersion threeModule orbitControls reportHtml reportCss reportJs loaderJs)\n"
  "set(FILES \"${CMAKE_CURRENT_BINARY_DIR}/threeVersion.txt\" \"${TubeVote_THREE_DIR}/build/three.module.min.js\"
  \"${TubeVote_THREE_DIR}/examples/jsm/controls/OrbitControls.js\" \"${_res}/report.html\" \"${_res}/report.css\"
  \"${_res}/report.js\" \"${_res}/loader.js\")\n")
add_custom_command(OUTPUT ${_assets_cxx}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_assets_cxx} -DLIST=${_asset_list}
    -P ${PROJECT_SOURCE_DIR}/CMake/TubeVoteEmbedAssets.cmake
  DEPENDS ${_asset_files} ${_asset_list} ${PROJECT_SOURCE_DIR}/CMake/TubeVoteEmbedAssets.cmake
  COMMENT "Inlining three.js ${TubeVote_THREE_VERSION} and the report's script into the report"
  VERBATIM)

add_library(TubeVoteReport src/tvRunFolder.cxx src/tvDisplaySurface.cxx src/tvReportPage.cxx ${_assets_cxx})
add_library(TubeVote::Report ALIAS TubeVoteReport)
target_include_directories(TubeVoteReport PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(TubeVoteReport PUBLIC TubeVoteIO nlohmann_json::nlohmann_json
  PRIVATE ${TubeVote_VTK_IO_LIBRARIES})
vtk_module_autoinit(TARGETS TubeVoteReport MODULES ${TubeVote_VTK_IO_LIBRARIES})
# The licence of the inlined renderer, installed with the other notices.
install(FILES ${TubeVote_THREE_DIR}/LICENSE DESTINATION share/doc/tubevote RENAME three.js-LICENSE)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test)
  add_subdirectory(test)
endif()
