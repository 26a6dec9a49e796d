# Used only by the libFuzzer build (TubeVote_BUILD_FUZZERS, clang).
# Debian's ITK 5.2 ships an itk_compiler_detection.h generated for GCC
# alone, which stops any other compiler with "Unsupported compiler". ITK's
# headers include it with quotes, so an -I shim cannot intercept it. Instead
# build an overlay of the ITK include folder: symbolic links to every header,
# except the two compiler-detection files, copied with clang presented as the
# GCC 12 it is compatible with. The overlay comes first on the include path.
function(tubevote_make_clang_itk_overlay itk_include overlay)
  file(MAKE_DIRECTORY ${overlay}/compilers)
  file(GLOB entries RELATIVE ${itk_include} ${itk_include}/*)
  foreach(entry IN LISTS entries)
    if(NOT entry STREQUAL "itk_compiler_detection.h" AND NOT entry STREQUAL "compilers"
       AND NOT EXISTS ${overlay}/${entry})
      file(CREATE_LINK ${itk_include}/${entry} ${overlay}/${entry} SYMBOLIC)
    endif()
  endforeach()
  file(READ ${itk_include}/itk_compiler_detection.h detection)
  string(REPLACE "#  if ITK_COMPILER_IS_GNU\n" "#  if ITK_COMPILER_IS_GNU || ITK_COMPILER_IS_Clang\n" detection "${detection}")
  file(WRITE ${overlay}/itk_compiler_detection.h "${detection}")
  file(READ ${itk_include}/compilers/ITK_COMPILER_INFO_GNU_CXX.h info)
  string(REPLACE "__GNUC_MINOR__" "2" info "${info}")
  string(REPLACE "__GNUC_PATCHLEVEL__" "0" info "${info}")
  string(REPLACE "__GNUC__" "12" info "${info}")
  string(REPLACE "defined(12)" "1" info "${info}")
  string(REPLACE "defined(2)" "1" info "${info}")
  string(REPLACE "defined(0)" "1" info "${info}")
  file(WRITE ${overlay}/compilers/ITK_COMPILER_INFO_GNU_CXX.h "${info}")
endfunction()
