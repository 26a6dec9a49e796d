tubevote_add_gtests(Report TubeVoteReport TubeVoteIO ${VTK_LIBRARIES})
