tubevote_add_gtests(IO TubeVoteIO TubeVoteTesting ${VTK_LIBRARIES} nlohmann_json::nlohmann_json)
