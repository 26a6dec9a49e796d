/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// PLY (ASCII or binary). vtkPLYReader reads the file, but only after
// tvPLYStructure has checked the header and walked the body: VTK's PLY code
// reads past the end of a truncated file and past the vertex array on a
// face index out of range.
#include "tvMeshReaders.h"

#include "tvInputError.h"
#include "tvPLYStructure.h"

#include <vtkPLYReader.h>
#include <vtkSmartPointer.h>

namespace tubevote
{
namespace detail
{
TriangleMeshType::Pointer
ReadPLYMesh(const std::string & path, MeshReadReport * report)
{
  const auto header = ReadPLYHeader(path);
  if (header.Count("face") == 0)
  {
    throw InputError(path, "the mesh has no faces (a PLY without faces is a point cloud)");
  }
  CheckPLYBody(path, header);
  auto reader = vtkSmartPointer<vtkPLYReader>::New();
  reader->SetFileName(path.c_str());
  return ReadPolyDataMesh(reader, path, "PLY", report);
}
} // namespace detail
} // namespace tubevote
