# Validation on real data (Documentation/Validation.md). The data lives in
# ../shared/data next to the repository (TubeVote_SHARED_DATA_DIR); CTest
# passes it as TUBEVOTE_SHARED_DATA and every test skips when it is absent.
# The tests run the tubevote executable, then compare its centerline.json
# with the reference centerline (tvValidationCompare.h).
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_library(TubeVoteValidation INTERFACE)
target_include_directories(TubeVoteValidation INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(TubeVoteValidation INTERFACE TubeVoteIO TubeVoteGraph ${VTK_LIBRARIES})

# Comparison tool for Utilities/validate.sh.
add_executable(tvCompareCenterline Tools/tvCompareCenterline.cxx)
target_link_libraries(tvCompareCenterline PRIVATE TubeVoteValidation CLI11::CLI11)
vtk_module_autoinit(TARGETS tvCompareCenterline MODULES ${VTK_LIBRARIES})

tubevote_add_gtests(Validation TubeVoteValidation TubeVoteIO TubeVoteTesting TubeVoteCommandRunner ${VTK_LIBRARIES}
  nlohmann_json::nlohmann_json)
if(TubeVote_BUILD_TESTING)
  file(GLOB validation_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cxx)
  foreach(src IN LISTS validation_tests)
    get_filename_component(name ${src} NAME_WE)
    target_compile_definitions(${name} PRIVATE TUBEVOTE_EXECUTABLE="$<TARGET_FILE:tubevote>"
      TUBEVOTE_VALIDATION_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
    add_dependencies(${name} tubevote)
    vtk_module_autoinit(TARGETS ${name} MODULES ${VTK_LIBRARIES})
  endforeach()
endif()
