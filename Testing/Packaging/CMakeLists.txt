# Packaging test: `cmake --install` into a temporary prefix, then a separate
# project (consumer/) finds TubeVote there, links TubeVote::TubeVote, builds
# and runs. It compiles one small file, so it takes about a minute.
if(NOT TubeVote_BUILD_TESTING OR NOT TARGET tubevote)
  return()
endif()
add_test(NAME Packaging.InstallAndConsume
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunConsumerTest.cmake)
set_tests_properties(Packaging.InstallAndConsume PROPERTIES TIMEOUT 600 LABELS "packaging")
