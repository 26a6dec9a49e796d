# Install and export TubeVote (standalone builds only): the headers of every
# module into include/TubeVote, the libraries, and TubeVoteConfig.cmake,
# TubeVoteConfigVersion.cmake and TubeVoteTargets.cmake so that another
# project can find_package(TubeVote) and link TubeVote::TubeVote. The
# tubevote executable installs itself (Applications/tubevote).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TubeVote_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/TubeVote)
set(_tv_modules Core Sources Graph Pipeline)
if(TARGET TubeVoteIO)
  list(APPEND _tv_modules IO)
endif()

# TubeVote::TubeVote, the one target a user links.
add_library(TubeVote INTERFACE)
add_library(TubeVote::TubeVote ALIAS TubeVote)
set(_tv_targets TubeVote)
if(TubeVote_USE_SANITIZERS)
  # Libraries compiled with the sanitizers need their runtimes at link time:
  # a project that links an installed sanitizer build gets the flag too.
  target_link_options(TubeVote INTERFACE -fsanitize=address,undefined)
endif()
foreach(module IN LISTS _tv_modules)
  target_link_libraries(TubeVote INTERFACE TubeVote${module})
  set_target_properties(TubeVote${module} PROPERTIES EXPORT_NAME ${module})
  list(APPEND _tv_targets TubeVote${module})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/Modules/${module}/include/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/TubeVote
    COMPONENT Development
    FILES_MATCHING PATTERN "*.h" PATTERN "*.hxx")
endforeach()

install(TARGETS ${_tv_targets} EXPORT TubeVoteTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT TubeVoteTargets NAMESPACE TubeVote::
  DESTINATION ${TubeVote_INSTALL_CMAKEDIR} COMPONENT Development)

# What the config must find again: the same ITK components and VTK modules.
set(TubeVote_CONFIG_HAS_IO OFF)
if(TARGET TubeVoteIO)
  set(TubeVote_CONFIG_HAS_IO ON)
endif()
string(REPLACE ";" " " TubeVote_CONFIG_ITK_COMPONENTS "${ITK_MODULES_REQUESTED}")
set(TubeVote_CONFIG_VTK_COMPONENTS "")
if(TARGET TubeVoteIO)
  # The VTK modules TubeVoteIO really links (a static library's private
  # dependencies are part of its export).
  get_target_property(_tv_io_links TubeVoteIO LINK_LIBRARIES)
  foreach(lib IN LISTS _tv_io_links)
    if(lib MATCHES "^VTK::(.+)$")
      string(APPEND TubeVote_CONFIG_VTK_COMPONENTS " ${CMAKE_MATCH_1}")
    endif()
  endforeach()
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/CMake/TubeVoteConfig.cmake.in
  ${PROJECT_BINARY_DIR}/TubeVoteConfig.cmake
  INSTALL_DESTINATION ${TubeVote_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/TubeVoteConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/TubeVoteConfig.cmake ${PROJECT_BINARY_DIR}/TubeVoteConfigVersion.cmake
  DESTINATION ${TubeVote_INSTALL_CMAKEDIR} COMPONENT Development)
