# ITK module description, used only when TubeVote is built inside an ITK
# source tree (as a remote module). A standalone build ignores this file.
get_filename_component(MY_CURRENT_DIR "${CMAKE_CURRENT_LIST_FILE}" PATH)
file(READ "${MY_CURRENT_DIR}/README.md" DOCUMENTATION)

# Besides these ITK modules, TubeVote needs nanoflann (header-only k-d trees:
# Core's NanoflannPointAdaptor, the graph filters' neighbour searches), found
# by the top CMakeLists.txt with find_package(nanoflann).
itk_module(TubeVote
  DEPENDS
    ITKCommon
    ITKImageGrid
    ITKImageIntensity
    ITKImageFilterBase
    ITKThresholding
    ITKImageGradient
    ITKSmoothing
    ITKFastMarching
    ITKConnectedComponents
    ITKDistanceMap
    ITKMathematicalMorphology
    ITKBinaryMathematicalMorphology
    ITKMesh
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
)
