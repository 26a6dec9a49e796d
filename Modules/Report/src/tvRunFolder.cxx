/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvRunFolder.h"

#include "tvInputError.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

namespace tubevote
{
namespace fs = std::filesystem;

namespace
{
/** A file of the recorded size, or empty. */
bool
IsRecordedInput(const fs::path & path, std::uint64_t bytes)
{
  std::error_code error;
  if (path.empty() || !fs::is_regular_file(path, error))
    return false;
  return bytes == 0 || fs::file_size(path, error) == bytes;
}
/** Vertex ids in [0, n). */
bool
AreVertexIds(const nlohmann::json & ids, std::size_t n)
{
  return ids.is_array() && std::all_of(ids.begin(), ids.end(), [n](const nlohmann::json & id) {
           return id.is_number_unsigned() && id.get<std::size_t>() < n;
         });
}

/** What the page reads of the graph: a position (three numbers) and a
 * radius per vertex, edges of two vertex ids, branches of vertex ids. */
void
CheckGraph(const nlohmann::json & graph, const std::string & path)
{
  const auto & vertices = graph["vertices"];
  for (std::size_t i = 0; i < vertices.size(); ++i)
  {
    const auto & v = vertices[i];
    const bool   ok = v.is_object() && v.contains("position") && v["position"].is_array() &&
                    v["position"].size() == 3 &&
                    std::all_of(v["position"].begin(), v["position"].end(),
                                [](const nlohmann::json & x) { return x.is_number(); }) &&
                    v.contains("radius") && v["radius"].is_number();
    if (!ok)
      throw InputError(path, "vertex " + std::to_string(i) + " has no position [x, y, z] and radius");
  }
  const std::size_t n = vertices.size();
  for (const auto & e : graph["edges"])
  {
    if (!AreVertexIds(e, n) || e.size() != 2)
      throw InputError(path, "an edge is not two vertex ids below " + std::to_string(n) + ": " + e.dump());
  }
  for (const auto & b : graph["branches"])
  {
    if (!AreVertexIds(b, n))
      throw InputError(path, "a branch is not a list of vertex ids below " + std::to_string(n));
  }
}
} // namespace

RunFolder
ReadRunFolder(const std::string & folder)
{
  std::error_code error;
  if (!fs::exists(folder, error))
    throw InputError(folder, "no such folder");
  if (!fs::is_directory(folder, error))
    throw InputError(folder, "is not a folder: give the output folder of `tubevote centerline`");
  const fs::path json = fs::path(folder) / "centerline.json";
  if (!fs::is_regular_file(json, error))
    throw InputError(folder, "holds no centerline.json: not the output folder of `tubevote centerline`");
  return ReadRunFolder(folder, json.string());
}

RunFolder
ReadRunFolder(const std::string & folder, const std::string & jsonPath)
{
  std::error_code error;
  const fs::path  json(jsonPath);
  RunFolder       run;
  run.folder = folder;
  std::ifstream in(json, std::ios::binary);
  if (!in)
    throw InputError(json.string(), "cannot be read");
  try
  {
    run.graph = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::parse_error & e)
  {
    throw InputError(json.string(), std::string("is not valid JSON (") + e.what() + ")");
  }
  for (const char * key : { "vertices", "edges", "branches" })
  {
    if (!run.graph.is_object() || !run.graph.contains(key) || !run.graph[key].is_array())
      throw InputError(json.string(), std::string("has no \"") + key + "\" array: not a TubeVote centerline.json");
  }
  CheckGraph(run.graph, json.string());

  // The input: where the run read it, else by its name beside the folder.
  const nlohmann::json record = run.graph.value("run", nlohmann::json::object());
  const std::string    name = record.value("input", std::string());
  const std::string    recorded = record.value("inputPath", std::string());
  const std::uint64_t  bytes = record.value("inputBytes", std::uint64_t{ 0 });
  if (name.empty() && recorded.empty())
  {
    run.inputNote = "the run records no input file";
    return run;
  }
  const fs::path parent = fs::absolute(folder, error).parent_path();
  const std::vector<fs::path> candidates = name.empty() ? std::vector<fs::path>{ recorded }
                                                        : std::vector<fs::path>{ recorded, parent / name, name };
  for (const fs::path & candidate : candidates)
  {
    if (IsRecordedInput(candidate, bytes))
    {
      run.inputPath = candidate.string();
      return run;
    }
  }
  std::ostringstream note;
  note << "the input " << (recorded.empty() ? name : recorded) << " is no longer there"
       << (bytes ? " (or its size is no longer the run's " + std::to_string(bytes) + " bytes)" : "");
  run.inputNote = note.str();
  return run;
}
} // namespace tubevote
