/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvThicknessIO.h"

#include "tvInputError.h"
#include "tvRunIdFieldData.h"
#include "tvVTKErrorCapture.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include <cerrno>

#include <stdexcept>

namespace tubevote
{
namespace
{
template <typename TPointsContainer>
vtkSmartPointer<vtkPoints>
ToVTKPoints(const TPointsContainer * container)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToFloat();
  if (container == nullptr)
  {
    return points;
  }
  points->SetNumberOfPoints(static_cast<vtkIdType>(container->Size()));
  vtkIdType k = 0;
  for (auto it = container->Begin(); it != container->End(); ++it, ++k)
  {
    // Point ids of itk::Mesh are dense 0..N-1 for meshes made by ReadTriangleMesh.
    points->SetPoint(static_cast<vtkIdType>(it.Index()), it.Value()[0], it.Value()[1], it.Value()[2]);
  }
  return points;
}

void
WritePolyData(vtkPolyData * polyData, const std::string & path, const std::string & runId)
{
  detail::AddRunIdFieldData(polyData, runId);
  detail::VTKErrorCapture capture;
  auto                    writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  capture.Watch(writer);
  writer->SetFileName(path.c_str());
  writer->SetInputData(polyData);
  // Raw appended data, LZ4 at its fastest: no base64 pass, and the
  // compression no longer sets the pace of the run's last step (zlib level 1
  // did on the 100k-face benchmark: Performance.md, sixth round). VTK reads
  // LZ4 since 8.1 (ParaView 5.5, Slicer 4.10).
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToLZ4();
  writer->SetCompressionLevel(1);
  errno = 0;
  if (writer->Write() == 0 || capture.HasError())
  {
    detail::ThrowVTKWriteError(path, writer->GetErrorCode(), errno);
  }
}
} // namespace

void
WriteThicknessVTP(const TriangleMeshType & mesh, const std::vector<float> & perFaceThickness, const std::string & path,
                  const std::string & runId)
{
  const std::size_t numberOfCells = mesh.GetNumberOfCells();
  if (perFaceThickness.size() != numberOfCells)
  {
    throw std::invalid_argument("WriteThicknessVTP: " + std::to_string(perFaceThickness.size()) +
                                " thickness values for " + std::to_string(numberOfCells) + " faces");
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  auto points = ToVTKPoints(mesh.GetPoints());
  polyData->SetPoints(points);
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(static_cast<vtkIdType>(numberOfCells), static_cast<vtkIdType>(3 * numberOfCells));
  auto thickness = vtkSmartPointer<vtkFloatArray>::New();
  thickness->SetName("Thickness");
  thickness->SetNumberOfComponents(1);
  if (mesh.GetCells() != nullptr)
  {
    std::size_t k = 0;
    for (auto it = mesh.GetCells()->Begin(); it != mesh.GetCells()->End(); ++it, ++k)
    {
      const auto * cell = it.Value();
      if (cell->GetNumberOfPoints() != 3)
      {
        throw std::invalid_argument("WriteThicknessVTP: cell " + std::to_string(it.Index()) + " is not a triangle");
      }
      vtkIdType ids[3];
      auto      p = cell->PointIdsBegin();
      for (int c = 0; c < 3; ++c, ++p)
      {
        ids[c] = static_cast<vtkIdType>(*p);
      }
      polys->InsertNextCell(3, ids);
      thickness->InsertNextValue(perFaceThickness[k]);
    }
  }
  polyData->SetPolys(polys);
  polyData->GetCellData()->AddArray(thickness);
  polyData->GetCellData()->SetActiveScalars("Thickness");
  WritePolyData(polyData, path, runId);
}

void
WriteThicknessVTP(const itk::OrientedPointSet3 & pointSet, const std::vector<float> & perPointThickness,
                  const std::string & path, const std::string & runId)
{
  const std::size_t n = pointSet.GetNumberOfPoints();
  if (perPointThickness.size() != n)
  {
    throw std::invalid_argument("WriteThicknessVTP: " + std::to_string(perPointThickness.size()) +
                                " thickness values for " + std::to_string(n) + " points");
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(ToVTKPoints(pointSet.GetPoints()));
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  auto thickness = vtkSmartPointer<vtkFloatArray>::New();
  thickness->SetName("Thickness");
  thickness->SetNumberOfComponents(1);
  thickness->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i)
  {
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
    thickness->SetValue(id, perPointThickness[i]);
  }
  polyData->SetVerts(verts);
  polyData->GetPointData()->AddArray(thickness);
  polyData->GetPointData()->SetActiveScalars("Thickness");
  const auto * data = pointSet.GetPointData();
  if (data != nullptr && data->Size() == n)
  {
    auto normals = vtkSmartPointer<vtkFloatArray>::New();
    normals->SetName("Normals");
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(static_cast<vtkIdType>(n));
    for (auto it = data->Begin(); it != data->End(); ++it)
    {
      const float v[3] = { it.Value()[0], it.Value()[1], it.Value()[2] };
      normals->SetTypedTuple(static_cast<vtkIdType>(it.Index()), v);
    }
    polyData->GetPointData()->SetNormals(normals);
  }
  WritePolyData(polyData, path, runId);
}

} // namespace tubevote
