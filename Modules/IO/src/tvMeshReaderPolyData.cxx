/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// The mesh readers that go through VTK (PLY, VTP): a vtkPolyData reader run
// with its messages captured, its cells turned into the shared arrays.
#include "tvMeshReaderCommon.h"
#include "tvMeshReaders.h"

#include "tvInputError.h"
#include "tvVTKErrorCapture.h"

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkAlgorithm.h>

namespace tubevote
{
namespace detail
{
namespace
{
/** Points and polygons (and triangle strips, split into triangles) of a
 * vtkPolyData; vertex and line cells are ignored. Indices are not touched
 * here, so out-of-range ids reach BuildCheckedTriangleMesh() and its message. */
void
PolyDataToArrays(vtkPolyData * polyData, std::vector<double> & points, FaceList & faces)
{
  points.clear();
  faces.clear();
  if (polyData == nullptr)
  {
    return;
  }
  if (polyData->GetPoints() != nullptr)
  {
    const vtkIdType n = polyData->GetPoints()->GetNumberOfPoints();
    points.resize(3 * static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      polyData->GetPoints()->GetPoint(i, &points[3 * static_cast<std::size_t>(i)]);
    }
  }
  vtkIdType         npts = 0;
  const vtkIdType * ids = nullptr;
  if (vtkCellArray * polys = polyData->GetPolys())
  {
    for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
    {
      faces.emplace_back(ids, ids + npts);
    }
  }
  if (vtkCellArray * strips = polyData->GetStrips())
  {
    for (strips->InitTraversal(); strips->GetNextCell(npts, ids);)
    {
      for (vtkIdType k = 0; k + 2 < npts; ++k)
      {
        if (k % 2 == 0)
        {
          faces.push_back({ ids[k], ids[k + 1], ids[k + 2] });
        }
        else
        {
          faces.push_back({ ids[k + 1], ids[k], ids[k + 2] });
        }
      }
    }
  }
}
} // namespace

TriangleMeshType::Pointer
ReadPolyDataMesh(vtkAlgorithm * reader, const std::string & path, const std::string & format,
                 MeshReadReport * report)
{
  VTKErrorCapture capture;
  capture.Watch(reader);
  reader->Update();
  if (capture.HasError())
  {
    const std::string message = capture.GetErrorMessage();
    throw InputError(path, "cannot read " + format + " file" + (message.empty() ? "" : ": " + message));
  }
  std::vector<double> points;
  FaceList            faces;
  PolyDataToArrays(vtkPolyData::SafeDownCast(reader->GetOutputDataObject(0)), points, faces);
  if (report != nullptr)
  {
    report->format = format;
  }
  return BuildCheckedTriangleMesh(points, faces, path, report, 0);
}
} // namespace detail
} // namespace tubevote
