/*=========================================================================
 *  TubeVote command line: the 3D Slicer return-parameter file.
 *=========================================================================*/
#ifndef tvReturnParameters_h
#define tvReturnParameters_h

#include <cstddef>
#include <string>

namespace tubevote
{
/** The return parameters the Slicer module declares (the "Results" group
 * of SlicerModuleDescription(), tvSlicerModule.cxx): every successful run
 * (mesh, point cloud, volume, `--label all`) writes all of them.
 * - vertexCount, branchCount: of the graph written to centerline.json;
 * - totalLength: the sum of its edge lengths, mm;
 * - rmaxUsed: the largest radius r_max the run used, mm (given or
 *   estimated; with `--label all` the largest of the labels'). */
struct ReturnParameters
{
  std::size_t vertexCount{ 0 };
  std::size_t branchCount{ 0 };
  double      totalLength{ 0.0 };
  double      rmaxUsed{ 0.0 };
};

/** Writes \a values to \a path as Slicer reads them: one `name = value`
 * line per parameter, integers in decimal, doubles in the shortest form
 * that reads back to the same value (so they equal centerline.json's).
 * Returns false when the file cannot be written. */
bool
WriteReturnParameterFile(const std::string & path, const ReturnParameters & values);
} // namespace tubevote

#endif
