# A project outside the TubeVote tree: it finds an installed TubeVote the way
# a user's project would, links TubeVote::TubeVote, and runs a tiny vote.
cmake_minimum_required(VERSION 3.16)
project(TubeVoteConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(TubeVote 0.1 REQUIRED)

add_executable(tubevote_consumer main.cxx)
target_link_libraries(tubevote_consumer PRIVATE TubeVote::TubeVote)
