# Google Benchmark targets of the TubeVote pipeline (accumulation, confidence,
# graph extraction) on synthetic branching tubes. Run them with
# Testing/Benchmarks/run_benchmarks.sh; see Documentation/Performance.md.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "TubeVote: Google Benchmark not found, the benchmarks are not built")
  return()
endif()

add_executable(tvPipelineBenchmark tvPipelineBenchmark.cxx)
target_link_libraries(tvPipelineBenchmark PRIVATE TubeVoteTesting TubeVoteGraph TubeVoteSources TubeVoteCore benchmark::benchmark)

# Writing crop-sized maps onto a large grid (tvNrrdOnGridWriter.h). Needs
# TubeVoteIO (VTK), which is added after Testing/: guard on the option, as
# Testing/Validation does.
if(TubeVote_BUILD_APPLICATIONS)
  add_executable(tvMapWriterBenchmark tvMapWriterBenchmark.cxx)
  target_link_libraries(tvMapWriterBenchmark PRIVATE TubeVoteIO benchmark::benchmark)
endif()
