if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tubevote/CMakeLists.txt)
  add_subdirectory(tubevote)
endif()
