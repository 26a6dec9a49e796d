/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvRunFolder_h
#define tvRunFolder_h

#include <nlohmann/json.hpp>

#include <string>

namespace tubevote
{
/** \brief What the report of a run reads from its output folder.
 *
 * ReadRunFolder() reads `<folder>/centerline.json` (WriteCenterlineGraphJSON,
 * tvCenterlineGraphIO.h) and finds the run's input from its "run" record:
 * "inputPath" (the absolute path of the input when the run was made), then
 * the input's name beside the folder and in the working directory. The
 * input counts as found only when its size is the recorded "inputBytes"
 * (a file of that name that changed since is reported, not shown).
 * - folder: the run folder as given;
 * - graph: centerline.json as read (vertices, edges, branches,
 *   branchMeasurements, components, parameters, run, extraction, summary,
 *   timings);
 * - inputPath: the input file found, or empty; inputNote: why it is
 *   empty ("the input ... is no longer there"), or empty.
 * \sa ReadRunFolder, MakeReportData
 * \ingroup TubeVoteReport */
struct RunFolder
{
  std::string    folder;
  nlohmann::json graph;
  std::string    inputPath;
  std::string    inputNote;
};

/** Reads the run folder \a folder. Throws InputError (one line, naming the
 * path) when it is no folder, holds no centerline.json, or the file is no
 * JSON, lacks "vertices", "edges" or "branches", or has a vertex without a
 * position and radius, or an edge or branch with an id out of range. */
RunFolder
ReadRunFolder(const std::string & folder);

/** As ReadRunFolder(), with the run's centerline.json at \a jsonPath (a
 * temporary name while the run is being written, `centerline --report`). */
RunFolder
ReadRunFolder(const std::string & folder, const std::string & jsonPath);
} // namespace tubevote

#endif
