# The 3D Slicer CLI module: a wrapper that runs `tubevote centerline`.
# Slicer runs every extension-less file of a module folder with --xml, so the
# wrapper lives in a folder of its own, never in bin/ next to other programs:
#  - build tree: <build>/slicer-modules/TubeVoteCenterline (finds ../bin/tubevote);
#  - install:    <prefix>/lib/tubevote/slicer-modules/TubeVoteCenterline
#                (finds <prefix>/bin/tubevote).
set(TubeVote_SLICER_MODULE_DIR ${CMAKE_BINARY_DIR}/slicer-modules CACHE INTERNAL "Build-tree Slicer module folder")
file(MAKE_DIRECTORY ${TubeVote_SLICER_MODULE_DIR})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/TubeVoteCenterline ${TubeVote_SLICER_MODULE_DIR}/TubeVoteCenterline
  COPYONLY)
install(PROGRAMS TubeVoteCenterline DESTINATION lib/tubevote/slicer-modules)
