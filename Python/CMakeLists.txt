# The Python package `tubevote`: a pybind11 extension (_core) over
# tubevote::RunPipeline and the IO readers and writers, plus the pure-Python
# package around it (tubevote/). Built into <build>/python/tubevote, which
# the tests put on PYTHONPATH; `cmake --install` copies it into
# TubeVote_PYTHON_INSTALL_DIR.
pybind11_add_module(_core MODULE src/tvPythonModule.cxx)
target_link_libraries(_core PRIVATE TubeVoteIO TubeVotePipeline TubeVoteGraph TubeVoteSources TubeVoteCore
  ${ITK_LIBRARIES})
set(TubeVote_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python/tubevote)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TubeVote_PYTHON_BUILD_DIR})
file(GLOB _tv_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tubevote/*.py)
foreach(_source IN LISTS _tv_python_sources)
  get_filename_component(_name ${_source} NAME)
  configure_file(${_source} ${TubeVote_PYTHON_BUILD_DIR}/${_name} COPYONLY)
endforeach()

if(NOT DEFINED TubeVote_PYTHON_INSTALL_DIR)
  if(Python3_SITEARCH AND Python3_SITEARCH MATCHES "^/usr/lib/python3/dist-packages")
    set(_tv_python_default lib/python3/dist-packages) # Debian's, relative to the prefix
  elseif(Python3_SITEARCH)
    set(_tv_python_default ${Python3_SITEARCH})
  else()
    set(_tv_python_default lib/python3/dist-packages)
  endif()
  set(TubeVote_PYTHON_INSTALL_DIR ${_tv_python_default} CACHE PATH
    "Where `cmake --install` puts the tubevote Python package (relative: to CMAKE_INSTALL_PREFIX)")
endif()
install(TARGETS _core LIBRARY DESTINATION ${TubeVote_PYTHON_INSTALL_DIR}/tubevote)
install(FILES ${_tv_python_sources} DESTINATION ${TubeVote_PYTHON_INSTALL_DIR}/tubevote)

if(TubeVote_BUILD_TESTING)
  add_test(NAME TubeVotePython
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(TubeVotePython PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TUBEVOTE_EXECUTABLE=$<TARGET_FILE:tubevote>;TUBEVOTE_PHANTOM=$<TARGET_FILE:tvMakePhantom>;TUBEVOTE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 900 LABELS "python")
  add_test(NAME TubeVotePython.Install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
      -DINSTALL_DIR=${TubeVote_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/RunInstallTest.cmake)
  set_tests_properties(TubeVotePython.Install PROPERTIES TIMEOUT 600 LABELS "python;packaging")
  # pip without network or scikit-build (setup.py builds _core in this build folder, up to date here).
  set(_tv_pip_dir ${CMAKE_CURRENT_BINARY_DIR}/pip-test)
  add_test(NAME TubeVotePython.Pip
    COMMAND sh -c "rm -rf '${_tv_pip_dir}' && TUBEVOTE_BUILD_DIR='${PROJECT_BINARY_DIR}' '${Python3_EXECUTABLE}' -m pip install -q --no-build-isolation --no-index --target '${_tv_pip_dir}' '${CMAKE_CURRENT_SOURCE_DIR}' && cd / && PYTHONPATH='${_tv_pip_dir}' '${Python3_EXECUTABLE}' -c \"import tubevote; assert tubevote.__file__.startswith('${_tv_pip_dir}'); print(tubevote.centerline_file('${PROJECT_SOURCE_DIR}/Examples/Data/partial-scan-tree.off', rmax=5))\"")
  set_tests_properties(TubeVotePython.Pip PROPERTIES TIMEOUT 600 LABELS "python;packaging" RUN_SERIAL TRUE)
endif()
