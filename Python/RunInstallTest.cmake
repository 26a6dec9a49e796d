# `cmake --install` of the build into a staging folder (DESTDIR), then a
# fresh interpreter imports tubevote from the installed site-packages folder
# (not from the build) and runs it on a small volume.
# -D: BUILD_DIR, WORK_DIR, INSTALL_DIR (TubeVote_PYTHON_INSTALL_DIR), PYTHON.
file(REMOVE_RECURSE ${WORK_DIR})
set(_prefix /opt/tubevote-python-test)
set(ENV{DESTDIR} ${WORK_DIR}/stage)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix}
  RESULT_VARIABLE _rc OUTPUT_QUIET)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${_rc}")
endif()
if(IS_ABSOLUTE ${INSTALL_DIR})
  set(_site ${WORK_DIR}/stage${INSTALL_DIR})
else()
  set(_site ${WORK_DIR}/stage${_prefix}/${INSTALL_DIR})
endif()
if(NOT EXISTS ${_site}/tubevote/__init__.py)
  message(FATAL_ERROR "the package is not installed in ${_site}/tubevote")
endif()
set(ENV{PYTHONPATH} ${_site})
execute_process(COMMAND ${PYTHON} -c "
import numpy as np, tubevote
assert tubevote.__file__.startswith('${_site}'), tubevote.__file__
z, y, x = np.mgrid[0:40, 0:24, 0:24]
c = tubevote.centerline(((x - 12) ** 2 + (y - 12) ** 2 <= 16) & (z > 4) & (z < 36))
assert len(c.endpoints) == 2 and len(c.junctions) == 0, c
print('installed tubevote:', tubevote.__file__, c)
" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "the installed package failed: ${_rc}")
endif()
