/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  What kind of input a path names, from its extension: the one rule of
 *  the CLI (`centerline`, `render`) and the Python package.
 *=========================================================================*/
#ifndef tvInputKind_h
#define tvInputKind_h

#include "tvPipelineInputKind.h"
#include "tvPointCloudIO.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace tubevote
{
/** Lower-case copy of `s` (ASCII). */
inline std::string
Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

inline bool
EndsWith(const std::string & s, const std::string & suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/** The pipeline's input kinds (tvPipelineInputKind.h). */
using InputKind = PipelineInputKind;

/** The input kind from the extension (case-insensitive): the ITK image
 * formats are volumes; .xyz/.txt/.pts/.asc, and .ply files without faces,
 * are point clouds; everything else is a mesh. Used by `centerline`, by
 * `render` and by Python's tubevote.centerline(path), so that all read a
 * path the same way. */
inline InputKind
ClassifyInput(const std::string & path)
{
  const std::string p = Lower(path);
  for (const char * ext : { ".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd" })
  {
    if (EndsWith(p, ext))
    {
      return InputKind::Volume;
    }
  }
  for (const char * ext : { ".xyz", ".txt", ".pts", ".asc" })
  {
    if (EndsWith(p, ext))
    {
      return InputKind::PointCloud;
    }
  }
  if (EndsWith(p, ".ply") && IsPointCloudFile(path))
  {
    return InputKind::PointCloud;
  }
  return InputKind::Mesh;
}
} // namespace tubevote

#endif
