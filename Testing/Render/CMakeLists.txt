# Rendering tests: `tubevote render` / `centerline --png` pictures, checked
# by reading the PNG back. Added from Applications/tubevote (needs VTK).
# Without a DISPLAY the code starts its own Xvfb; the tests skip (and say
# why) only when no OpenGL context can be created at all.
set(_app ${PROJECT_SOURCE_DIR}/Applications/tubevote)
add_executable(tvRenderTest tvRenderTest.cxx ${_app}/tvRender.cxx ${_app}/tvRenderOptions.cxx ${_app}/tvHeadless.cxx)
target_include_directories(tvRenderTest PRIVATE ${_app})
target_link_libraries(tvRenderTest PRIVATE TubeVotePipeline TubeVoteIO TubeVoteTesting TubeVoteGraph
  ${VTK_LIBRARIES} ${ITK_LIBRARIES} X11::X11 GTest::gtest GTest::gtest_main)
vtk_module_autoinit(TARGETS tvRenderTest MODULES ${VTK_LIBRARIES})
# Under the sanitizers, Mesa's software OpenGL (dlopen'ed, then unloaded, so
# LeakSanitizer cannot name it) leaks a few 56-byte blocks at exit: leak
# detection is off for the rendering tests only (ASan's other checks stay).
set(_render_env "")
if(TubeVote_USE_SANITIZERS)
  set(_render_env ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
gtest_discover_tests(tvRenderTest TEST_PREFIX "Render." DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300 ${_render_env})

# The command line end to end: phantom -> centerline --png, and render.
add_test(NAME Render.CLI.CenterlinePngAndRender
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tvRenderCLITest.sh
    $<TARGET_FILE:tubevote> $<TARGET_FILE:tvMakePhantom> ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(Render.CLI.CenterlinePngAndRender PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ${_render_env})
