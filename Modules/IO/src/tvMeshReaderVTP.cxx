/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// VTK XML PolyData (.vtp), read by vtkXMLPolyDataReader once it accepts the
// file (CanReadFile, its messages captured).
#include "tvMeshReaders.h"

#include "tvInputError.h"
#include "tvVTKErrorCapture.h"

#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

namespace tubevote
{
namespace detail
{
TriangleMeshType::Pointer
ReadVTPMesh(const std::string & path, MeshReadReport * report)
{
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  {
    VTKErrorCapture capture;
    if (!reader->CanReadFile(path.c_str()))
    {
      throw InputError(path, "not a VTK XML PolyData (.vtp) file");
    }
  }
  reader->SetFileName(path.c_str());
  return ReadPolyDataMesh(reader, path, "VTP", report);
}
} // namespace detail
} // namespace tubevote
