# Examples: small programs a newcomer can copy, each built here and run by the
# test suite on a tiny input (a generated phantom or the bundled sample).
if(NOT TARGET TubeVoteIO)
  return() # the examples read and write files: they need the IO module (VTK)
endif()

foreach(example tvExampleMeshPipeline tvExampleLabelImagePipeline tvExampleMaps tvExampleBranchLengths)
  add_executable(${example} ${example}.cxx)
  target_link_libraries(${example} PRIVATE TubeVotePipeline TubeVoteIO TubeVoteGraph TubeVoteSources TubeVoteCore ${ITK_LIBRARIES})
endforeach()

if(NOT TubeVote_BUILD_TESTING)
  return()
endif()

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(sample ${CMAKE_CURRENT_SOURCE_DIR}/Data/partial-scan-tree.off)

# Tiny inputs: a Y-shaped tube (trunk and two daughters) as a mesh and a mask.
add_test(NAME Examples.MakeInputs
  COMMAND ${CMAKE_COMMAND} -E make_directory ${work}/maps)
add_test(NAME Examples.MakeYBranchMesh COMMAND tvMakePhantom ybranch ${work}/ybranch.off --edge 0.5)
add_test(NAME Examples.MakeYBranchMask COMMAND tvMakePhantom ybranch ${work}/ybranch.nrrd --edge 0.5)
set_tests_properties(Examples.MakeInputs PROPERTIES FIXTURES_SETUP ExamplesWork)
set_tests_properties(Examples.MakeYBranchMesh Examples.MakeYBranchMask PROPERTIES
  FIXTURES_SETUP ExamplesInputs FIXTURES_REQUIRED ExamplesWork)

# Each example prints its counts; the expressions pin the expected topology
# (the bundled sample is a tree with 7 branches and 3 junctions, see Data/README.md).
add_test(NAME Examples.MeshPipeline
  COMMAND tvExampleMeshPipeline ${sample} 4.8 ${work}/partial-scan-tree.json)
set_tests_properties(Examples.MeshPipeline PROPERTIES
  FIXTURES_SETUP ExamplesCenterline FIXTURES_REQUIRED ExamplesWork
  PASS_REGULAR_EXPRESSION "branches: 7\njunctions: 3\n"
  FAIL_REGULAR_EXPRESSION "error:")

add_test(NAME Examples.LabelImagePipeline
  COMMAND tvExampleLabelImagePipeline ${work}/ybranch.nrrd 4 ${work}/ybranch-mask.json)
set_tests_properties(Examples.LabelImagePipeline PROPERTIES
  FIXTURES_REQUIRED ExamplesInputs
  PASS_REGULAR_EXPRESSION "branches: 3\njunctions: 1\n"
  FAIL_REGULAR_EXPRESSION "error:")

# tvExampleMaps fails unless the maps have a strong, confident crossing on the axis.
add_test(NAME Examples.Maps COMMAND tvExampleMaps ${work}/ybranch.off 4 ${work}/maps)
set_tests_properties(Examples.Maps PROPERTIES FIXTURES_REQUIRED ExamplesInputs)

add_test(NAME Examples.BranchLengths COMMAND tvExampleBranchLengths ${work}/partial-scan-tree.json)
set_tests_properties(Examples.BranchLengths PROPERTIES
  FIXTURES_REQUIRED ExamplesCenterline
  PASS_REGULAR_EXPRESSION "branch 6: [0-9]+ vertices, length [0-9.]+ mm[^\n]*\n7 branches, total length [1-9][0-9.]* mm"
  FAIL_REGULAR_EXPRESSION "error:")

# The Python example (Examples/Python): the radius along the longest branch of
# the Y-branch mask (trunk 2 mm, daughters 1.5 mm), plotted with matplotlib
# (Debian's python3-matplotlib, which Utilities/packages.sh installs).
if(TARGET _core)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib"
    RESULT_VARIABLE _tv_matplotlib_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(TARGET _core AND _tv_matplotlib_missing EQUAL 0)
  add_test(NAME Examples.PythonRadiusAlongLongestBranch
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Python/radius_along_longest_branch.py
      ${work}/ybranch.nrrd ${work}/radius-along-longest-branch.png --expect-radius 1.1 2.2)
  set_tests_properties(Examples.PythonRadiusAlongLongestBranch PROPERTIES
    FIXTURES_REQUIRED ExamplesInputs LABELS "python"
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg"
    PASS_REGULAR_EXPRESSION "longest branch [0-9]+: [0-9]+ vertices, 1[4-9][.][0-9]+ mm, median radius"
    FAIL_REGULAR_EXPRESSION "error:")
elseif(TARGET _core)
  message(STATUS "Examples/Python: matplotlib not found (python3-matplotlib), its test is left out")
endif()

# A cohort of three phantoms through the Snakemake workflow (skipped without snakemake).
if(TARGET tubevote)
  find_program(TubeVote_SNAKEMAKE snakemake)
  add_test(NAME Examples.Cohort
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cohort/test_cohort.sh
      $<TARGET_FILE:tubevote> $<TARGET_FILE:tvMakePhantom> ${CMAKE_CURRENT_BINARY_DIR}/cohort)
  set_tests_properties(Examples.Cohort PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
