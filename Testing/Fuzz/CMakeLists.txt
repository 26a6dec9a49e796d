# libFuzzer targets (clang only): configure with
#   CC=clang CXX=clang++ cmake -DTubeVote_BUILD_FUZZERS=ON ...
# and run them with Utilities/fuzz.sh TARGET SECONDS.
foreach(target tvFuzzMeshReader tvFuzzPointCloudReader tvFuzzPipeline tvFuzzVolumeReader)
  add_executable(${target} ${target}.cxx)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE TubeVoteIO TubeVoteGraph ${ITK_LIBRARIES})
endforeach()
