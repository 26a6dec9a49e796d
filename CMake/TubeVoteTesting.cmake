# tubevote_add_gtests(<module> <libraries...>)
# Builds one GoogleTest executable per *.cxx file in the calling folder and
# registers every TEST() in it with CTest. One test file per class, as in ITK.
function(tubevote_add_gtests module)
  if(NOT TubeVote_BUILD_TESTING)
    return()
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cxx)
  foreach(src IN LISTS test_sources)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${name}
      TEST_PREFIX "${module}."
      DISCOVERY_TIMEOUT 120
      PROPERTIES TIMEOUT 300 ENVIRONMENT "TUBEVOTE_SHARED_DATA=${TubeVote_SHARED_DATA_DIR}")
  endforeach()
endfunction()

# Real data used by validation tests when it exists. The tests skip cleanly
# when the folder is absent.
get_filename_component(_tv_shared "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(TubeVote_SHARED_DATA_DIR "${_tv_shared}" CACHE PATH "Folder with the shared validation data")
