# Tests of the 3D Slicer CLI module (issue 5): the --xml description against
# Applications/Slicer/ModuleDescription-subset.xsd (xmllint) and the real CLI
# options, the return-parameter file and the progress tags, the
# TubeVoteCenterline wrapper; and the segmented-volume path (anisotropic,
# rotated, shifted phantoms in .nrrd/.nii.gz/.mha, --label, --threshold,
# --labelmap-out). They run the real binary.
#
# Added from Applications/CMakeLists.txt (the tubevote target must exist).
if(NOT TubeVote_BUILD_TESTING OR NOT TARGET tubevote)
  return()
endif()
find_program(TubeVote_XMLLINT xmllint)
find_package(nlohmann_json REQUIRED)
foreach(name tvSlicerModuleTest tvVolumePathTest)
  add_executable(${name} ${name}.cxx)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/Applications/tubevote)
  target_link_libraries(${name} PRIVATE TubeVoteIO TubeVoteTesting TubeVoteCommandRunner
    nlohmann_json::nlohmann_json ${VTK_LIBRARIES} ${ITK_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TUBEVOTE_EXECUTABLE="$<TARGET_FILE:tubevote>"
    TUBEVOTE_SLICER_WRAPPER="${TubeVote_SLICER_MODULE_DIR}/TubeVoteCenterline"
    TUBEVOTE_SLICER_XSD="${PROJECT_SOURCE_DIR}/Applications/Slicer/ModuleDescription-subset.xsd"
    TUBEVOTE_XMLLINT="${TubeVote_XMLLINT}"
    TUBEVOTE_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work-${name}")
  add_dependencies(${name} tubevote)
  gtest_discover_tests(${name}
    TEST_PREFIX "Slicer."
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 600 LABELS "slicer")
endforeach()
