/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// The public entry points of tvMeshIO.h: the file checks and the choice of
// reader by extension. Each format's reader is in its own file
// (tvMeshReader<Format>.cxx, declared in tvMeshReaders.h); the checks they
// share, in tvMeshReaderCommon.cxx.
#include "tvMeshIO.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"
#include "tvMeshReaderCommon.h"
#include "tvMeshReaders.h"

namespace tubevote
{
TriangleMeshType::Pointer
BuildTriangleMesh(const std::vector<double> & points, const std::vector<std::vector<long long>> & faces,
                  const std::string & path, MeshReadReport * report)
{
  return detail::BuildCheckedTriangleMesh(points, faces, path, report, 0);
}

TriangleMeshType::Pointer
ReadTriangleMesh(const std::string & path, MeshReadReport * report)
{
  const std::uintmax_t fileSize = detail::CheckReadableFile(path);
  const std::string    ext = detail::LowerExtension(path);
  MeshReadReport       local;
  MeshReadReport *     out = report != nullptr ? report : &local;
  *out = MeshReadReport{};
  if (ext == ".off")
  {
    return detail::ReadOFFMesh(path, out);
  }
  if (ext == ".ply")
  {
    return detail::ReadPLYMesh(path, out);
  }
  if (ext == ".stl")
  {
    return detail::ReadSTLMesh(path, fileSize, out);
  }
  if (ext == ".obj")
  {
    return detail::ReadOBJMesh(path, out);
  }
  if (ext == ".vtk")
  {
    return detail::ReadLegacyVTKMesh(path, out);
  }
  if (ext == ".vtp")
  {
    return detail::ReadVTPMesh(path, out);
  }
  throw InputError(path,
                   "unsupported mesh extension '" + ext + "' (supported: .off .ply .stl .obj .vtk .vtp)");
}

} // namespace tubevote
