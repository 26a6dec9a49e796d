# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DBUILD_TYPE=...] -P RunConsumerTest.cmake
# Installs the TubeVote build tree into WORK_DIR/prefix, then configures,
# builds and runs the consumer project against that prefix only.
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "${var} is not set")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${prefix} ${consumer_build})

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${step}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${BUILD_TYPE})
foreach(file include/TubeVote/itkNormalAccumulationImageFilter.hxx include/TubeVote/itkCenterlineGraph.h
             include/TubeVote/tvCenterlineGraphIO.h bin/tubevote lib/tubevote/libtubevote-render.so)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
file(GLOB_RECURSE config ${prefix}/*/TubeVoteConfig.cmake)
file(GLOB_RECURSE config_version ${prefix}/*/TubeVoteConfigVersion.cmake)
if(NOT config OR NOT config_version)
  message(FATAL_ERROR "TubeVoteConfig.cmake or TubeVoteConfigVersion.cmake not installed")
endif()

# Only the temporary prefix may provide TubeVote (not the build tree).
run("configure consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/consumer -B ${consumer_build}
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
run("build consumer" ${CMAKE_COMMAND} --build ${consumer_build} --config ${BUILD_TYPE})
find_program(consumer tubevote_consumer PATHS ${consumer_build} ${consumer_build}/${BUILD_TYPE} NO_DEFAULT_PATH)
run("run consumer" ${consumer})
message(STATUS "${last_output}")
run("installed tubevote --version" ${prefix}/bin/tubevote --version)
message(STATUS "${last_output}")

# The installed tubevote finds its rendering module (loaded on first use,
# from ../lib/tubevote): `centerline --png` of a phantom draws a PNG. Without
# any OpenGL context the command says so ("cannot create an OpenGL"), which
# is accepted; a module that cannot be loaded is not.
set(phantom_mesh ${WORK_DIR}/ybranch.off)
run("phantom" ${BUILD_DIR}/bin/tvMakePhantom ybranch ${phantom_mesh})
# Leak detection off for this run only, as for the rendering tests: Mesa's
# software OpenGL leaks a few blocks at exit under the sanitizers.
execute_process(COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
  ${prefix}/bin/tubevote centerline ${phantom_mesh} --rmax 3 -o ${WORK_DIR}/ybranch
  --png ${WORK_DIR}/ybranch.png --png-size 320x240 --quiet
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0)
  if(NOT EXISTS ${WORK_DIR}/ybranch.png)
    message(FATAL_ERROR "installed tubevote centerline --png exited 0 but wrote no PNG")
  endif()
  message(STATUS "installed tubevote centerline --png: ok")
elseif(err MATCHES "cannot create an OpenGL" AND NOT err MATCHES "rendering module")
  message(STATUS "installed tubevote centerline --png: no OpenGL context here (${err}); the module loaded")
else()
  message(FATAL_ERROR "installed tubevote centerline --png failed (${rc}): ${err}")
endif()
