# TubeVote: centerline, radius and branching graph of tubular shapes by
# confidence vote in a normal-accumulation map (Kerautret et al., ICPR 2016).
#
# Two ways to build:
#  * standalone (the usual way): find_package(ITK) against an installed ITK
#    such as Debian's libinsighttoolkit5-dev;
#  * as a remote module inside an ITK source tree, where itk-module.cmake and
#    itk_module_impl() take over (ITK_SOURCE_DIR is defined there).
cmake_minimum_required(VERSION 3.16)

# ITK's HDF5 configuration needs the C language enabled.
project(TubeVote VERSION 0.1.0 LANGUAGES C CXX)

set(TubeVote_MODULE_DIRS Core Sources Graph Pipeline IO)

if(ITK_SOURCE_DIR)
  # Inside an ITK source tree: the ITK-only template modules form one ITK
  # module, TubeVote. The VTK-based IO, the application and the benchmarks
  # are only built standalone.
  set(TubeVote_INCLUDE_DIRS
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/Core/include
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/Sources/include
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/Graph/include
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/Pipeline/include)
  set(TubeVote_LIBRARIES TubeVote)
  itk_module_impl()
  # The non-template code (the graph and its clean-up, the pipeline) as the module library.
  file(GLOB TubeVote_SRCS ${CMAKE_CURRENT_SOURCE_DIR}/Modules/Graph/src/*.cxx
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/Pipeline/src/*.cxx)
  itk_module_add_library(TubeVote ${TubeVote_SRCS})
  # Core and Graph search neighbours with nanoflann (header-only, Debian's
  # libnanoflann-dev); itk_module() declares ITK modules only.
  find_package(nanoflann REQUIRED)
  target_link_libraries(TubeVote PUBLIC nanoflann::nanoflann)
  return()
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(TubeVote_BUILD_TESTING "Build the GoogleTest suite" ON)
option(TubeVote_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(TubeVote_BUILD_APPLICATIONS "Build the tubevote command line (needs VTK)" ON)
option(TubeVote_USE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TubeVote_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
option(TubeVote_BUILD_REPORT "Build the HTML report (tubevote report; fetches three.js from the npm registry)" ON)

if(TubeVote_BUILD_FUZZERS)
  # Coverage instrumentation for every TubeVote library; the fuzz targets
  # add the libFuzzer driver (Testing/Fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TubeVote_USE_SANITIZERS)
  # Every UB check is fatal except pointer-overflow, which stays recoverable
  # so that Utilities/ubsan.supp can silence it inside ITK 5.2's
  # neighbourhood iterators (third-party headers); halt_on_error=1 (see
  # Utilities/test.sh) still stops on any unsuppressed report.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
    -fsanitize-recover=pointer-overflow)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKImageGrid ITKImageIntensity ITKImageFilterBase ITKThresholding
  ITKImageGradient ITKSmoothing ITKFastMarching ITKConnectedComponents
  ITKDistanceMap ITKMathematicalMorphology ITKBinaryMathematicalMorphology ITKLabelMap ITKImageLabel
  ITKMesh ITKIOImageBase ITKIONRRD ITKIOMeta ITKIONIFTI ITKIOMeshBase ITKIOMeshOFF)
include(${ITK_USE_FILE})
if(TubeVote_BUILD_FUZZERS)
  include(CMake/TubeVoteClangITKOverlay.cmake)
  list(GET ITK_INCLUDE_DIRS 0 _tv_itk_include)
  tubevote_make_clang_itk_overlay(${_tv_itk_include} ${CMAKE_BINARY_DIR}/itk-clang-overlay)
  include_directories(BEFORE ${CMAKE_BINARY_DIR}/itk-clang-overlay)
endif()

include(CMake/TubeVoteTesting.cmake)
if(TubeVote_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(Modules/Core)
add_subdirectory(Modules/Sources)
add_subdirectory(Modules/Graph)
add_subdirectory(Modules/Pipeline)
add_subdirectory(Testing)

if(TubeVote_BUILD_APPLICATIONS)
  find_package(VTK 9 REQUIRED COMPONENTS
    CommonCore CommonDataModel IOXML IOLegacy IOPLY IOGeometry FiltersCore
    # tubevote render / --png (Applications/tubevote/tvRender.cxx)
    RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType InteractionStyle
    FiltersGeneral FiltersModeling FiltersSources IOImage)
  # The file-format modules: all that TubeVoteIO and the tubevote executable
  # link. The rendering ones are linked by tubevote's rendering module only
  # (Applications/tubevote/tvRenderModule.h), and by the tests.
  set(TubeVote_VTK_IO_LIBRARIES VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOCore
    VTK::IOXML VTK::IOLegacy VTK::IOPLY VTK::IOGeometry VTK::FiltersCore)
  add_subdirectory(Modules/IO)
  if(TubeVote_BUILD_REPORT)
    add_subdirectory(Modules/Report)
  else()
    message(STATUS "TubeVote_BUILD_REPORT is OFF: `tubevote report` and --report say the report is not built")
  endif()
  add_subdirectory(Applications)
  if(TubeVote_BUILD_FUZZERS)
    add_subdirectory(Testing/Fuzz)
  endif()
endif()

# The Python package (Python/): a pybind11 extension over RunPipeline and
# the IO module, so it needs the applications' VTK. Not in sanitizer or
# fuzzer builds: an instrumented extension needs libasan preloaded into
# the interpreter.
set(_tv_python_found OFF)
if(TubeVote_BUILD_APPLICATIONS AND NOT TubeVote_USE_SANITIZERS AND NOT TubeVote_BUILD_FUZZERS)
  # Debian's interpreter (its python3-numpy and python3-pytest) before any
  # other python3 on the PATH, unless one is given.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the tubevote package")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(_tv_python_found ON)
  endif()
endif()
option(TubeVote_BUILD_PYTHON "Build the tubevote Python package (needs pybind11 and the Python 3 headers)"
  ${_tv_python_found})
if(TubeVote_BUILD_PYTHON)
  if(NOT _tv_python_found)
    message(FATAL_ERROR "TubeVote_BUILD_PYTHON needs the applications (VTK), Python 3 development files and "
      "pybind11 (pybind11-dev), and no sanitizer or fuzzer build")
  endif()
  add_subdirectory(Python)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Examples/CMakeLists.txt)
  add_subdirectory(Examples)
endif()

# cmake --install: headers, libraries, tubevote, and TubeVoteConfig.cmake for
# find_package(TubeVote) (CMake/TubeVoteInstall.cmake); tested by Testing/Packaging.
include(CMake/TubeVoteInstall.cmake)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Testing/Packaging/CMakeLists.txt)
  add_subdirectory(Testing/Packaging)
endif()
