/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMeshToOrientedPointsFilter_hxx
#define itkMeshToOrientedPointsFilter_hxx

#include "itkMeshToOrientedPointsFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"

#include "itkCommonEnums.h"
#include "itkDisjointSets.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

namespace itk
{
namespace TubeVoteDetail
{
/** Per-face geometry computed in parallel by MeshToOrientedPointsFilter. */
struct MeshFaceRecord
{
  std::array<double, 3> m_Centroid{ { 0.0, 0.0, 0.0 } };
  std::array<double, 3> m_Normal{ { 0.0, 0.0, 0.0 } }; // unit, inward
  double                m_Area{ 0.0 };
  double                m_EdgeLengthSum{ 0.0 };
  unsigned int          m_NumberOfEdges{ 0 };
  bool                  m_Valid{ false };
};
} // namespace TubeVoteDetail

template <typename TInputMesh, typename TOutputPointSet>
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::MeshToOrientedPointsFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputMesh, typename TOutputPointSet>
void
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::SetInput(const InputMeshType * mesh)
{
  this->ProcessObject::SetNthInput(0, const_cast<InputMeshType *>(mesh));
}

template <typename TInputMesh, typename TOutputPointSet>
auto
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::GetInput() const -> const InputMeshType *
{
  return itkDynamicCastInDebugMode<const InputMeshType *>(this->GetPrimaryInput());
}

template <typename TInputMesh, typename TOutputPointSet>
void
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();

  if (std::isnan(m_NormalSmoothingRadius) || std::isinf(m_NormalSmoothingRadius))
  {
    itkExceptionMacro("NormalSmoothingRadius is " << m_NormalSmoothingRadius
                                                  << ": it must be finite (negative = automatic, 0 = off).");
  }
  if (!std::isfinite(m_MaximumSampleSpacing))
  {
    itkExceptionMacro("MaximumSampleSpacing is " << m_MaximumSampleSpacing
                                                 << " mm: it must be finite (0 = one sample per face, negative = "
                                                 << "2 x the mean edge length).");
  }
  if (m_MaximumSubdivisions < 1)
  {
    itkExceptionMacro("MaximumSubdivisions must be at least 1.");
  }
  if (!(m_RelativeAreaTolerance >= 0.0) || std::isinf(m_RelativeAreaTolerance))
  {
    itkExceptionMacro("RelativeAreaTolerance is " << m_RelativeAreaTolerance
                                                  << ": it must be finite and non-negative.");
  }

  const InputMeshType * mesh = this->GetInput();
  if (mesh == nullptr)
  {
    itkExceptionMacro("The input is not a mesh of type " << typeid(InputMeshType).name() << '.');
  }
  const auto * points = mesh->GetPoints();
  if (points == nullptr || points->Size() == 0)
  {
    itkExceptionMacro("The input mesh has no points.");
  }
  const auto * cells = mesh->GetCells();
  if (cells == nullptr || cells->Size() == 0)
  {
    itkExceptionMacro("The input mesh has no cells (" << points->Size() << " points).");
  }
  for (auto it = points->Begin(); it != points->End(); ++it)
  {
    const auto & p = it.Value();
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!std::isfinite(static_cast<double>(p[d])))
      {
        itkExceptionMacro("Input mesh point " << it.Index() << " has a non-finite coordinate: " << p << '.');
      }
    }
  }
}

template <typename TInputMesh, typename TOutputPointSet>
void
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::GenerateData()
{
  using TubeVoteDetail::MeshFaceRecord;

  const InputMeshType * mesh = this->GetInput();
  const auto *          points = mesh->GetPoints();
  const auto *          cells = mesh->GetCells();
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());

  m_NumberOfDegenerateFaces = 0;
  m_NumberOfSkippedCells = 0;
  m_MeanEdgeLength = 0.0;
  m_EffectiveNormalSmoothingRadius = 0.0;
  m_FaceIds.clear();
  m_FaceAreas.clear();
  m_WindingPatchIds.clear();
  m_NumberOfWindingPatches = 0;

  // 1. Flatten the polygonal cells (CSR of vertex ids and coordinates), in
  //    the container's order: the cells and their sizes in a serial walk of
  //    the container, then their vertices in parallel. The first bad vertex
  //    id in cell order is reported, whatever the threads.
  std::vector<IdentifierType>     cellIds;
  using CellType = typename InputMeshType::CellType;
  std::vector<const CellType *>   polygons;
  std::vector<SizeValueType>      offsets{ 0 };
  cellIds.reserve(cells->Size());
  polygons.reserve(cells->Size());
  offsets.reserve(cells->Size() + 1);
  for (auto it = cells->Begin(); it != cells->End(); ++it)
  {
    const CellType * cell = it.Value();
    const auto       type = cell->GetType();
    if (type != CellGeometryEnum::TRIANGLE_CELL && type != CellGeometryEnum::QUADRILATERAL_CELL &&
        type != CellGeometryEnum::POLYGON_CELL)
    {
      ++m_NumberOfSkippedCells;
      continue;
    }
    polygons.push_back(cell);
    cellIds.push_back(it.Index());
    offsets.push_back(offsets.back() + cell->GetNumberOfPoints());
  }
  const SizeValueType numberOfFaces = cellIds.size();
  if (numberOfFaces == 0)
  {
    itkExceptionMacro("The input mesh has no triangle or polygon cells among its " << cells->Size() << " cells.");
  }
  std::vector<IdentifierType> vertexIds(offsets.back());
  // Not value-initialised: the workers below write every element, and so
  // also fault its pages in, in parallel.
  const std::unique_ptr<double[]> vertexCoordinates(new double[3 * offsets.back()]);
  {
    constexpr SizeValueType chunkSize = 4096;
    const SizeValueType     chunks = (numberOfFaces + chunkSize - 1) / chunkSize;
    // Per chunk: its first face with a vertex id the mesh lacks (or none).
    std::vector<SizeValueType> badFace(chunks, NumericTraits<SizeValueType>::max());
    this->GetMultiThreader()->ParallelizeArray(
      0,
      chunks,
      [&](SizeValueType chunk) {
        const SizeValueType end = std::min(numberOfFaces, (chunk + 1) * chunkSize);
        for (SizeValueType f = chunk * chunkSize; f < end; ++f)
        {
          SizeValueType v = offsets[f];
          for (auto pid = polygons[f]->PointIdsBegin(); pid != polygons[f]->PointIdsEnd(); ++pid, ++v)
          {
            if (!points->IndexExists(*pid))
            {
              badFace[chunk] = f;
              return;
            }
            const auto & p = points->ElementAt(*pid);
            vertexIds[v] = *pid;
            for (unsigned int d = 0; d < 3; ++d)
            {
              vertexCoordinates[3 * v + d] = static_cast<double>(p[d]);
            }
          }
        }
      },
      nullptr);
    for (const SizeValueType f : badFace)
    {
      if (f != NumericTraits<SizeValueType>::max())
      {
        for (auto pid = polygons[f]->PointIdsBegin(); pid != polygons[f]->PointIdsEnd(); ++pid)
        {
          if (!points->IndexExists(*pid))
          {
            itkExceptionMacro("Cell " << cellIds[f] << " refers to point " << *pid
                                      << ", which the mesh does not have.");
          }
        }
      }
    }
  }

  // 2. Parallel pass: centroid, oriented unit normal, area, edge lengths.
  const double                sign = (m_Orientation == OrientationEnum::Outward) ? -1.0 : 1.0;
  std::vector<MeshFaceRecord> faces(numberOfFaces);
  this->GetMultiThreader()->ParallelizeArray(
    0,
    numberOfFaces,
    [&](SizeValueType f) {
      MeshFaceRecord &    rec = faces[f];
      const SizeValueType begin = offsets[f];
      const SizeValueType n = offsets[f + 1] - begin;
      if (n < 3)
      {
        return;
      }
      for (SizeValueType a = 0; a < n; ++a)
      {
        for (SizeValueType b = a + 1; b < n; ++b)
        {
          if (vertexIds[begin + a] == vertexIds[begin + b])
          {
            return;
          }
        }
      }
      const double * v = &vertexCoordinates[3 * begin];
      double         vectorArea[3] = { 0.0, 0.0, 0.0 };
      double         weightedCentroid[3] = { 0.0, 0.0, 0.0 };
      double         fanArea = 0.0;
      for (SizeValueType k = 1; k + 1 < n; ++k)
      {
        const double * v1 = v + 3 * k;
        const double * v2 = v + 3 * (k + 1);
        const double   e1[3] = { v1[0] - v[0], v1[1] - v[1], v1[2] - v[2] };
        const double   e2[3] = { v2[0] - v[0], v2[1] - v[1], v2[2] - v[2] };
        const double   c[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0] };
        const double   triangleArea = 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        for (unsigned int d = 0; d < 3; ++d)
        {
          vectorArea[d] += 0.5 * c[d];
          weightedCentroid[d] += triangleArea * (v[d] + v1[d] + v2[d]) / 3.0;
        }
        fanArea += triangleArea;
      }
      const double area = std::sqrt(vectorArea[0] * vectorArea[0] + vectorArea[1] * vectorArea[1] +
                                    vectorArea[2] * vectorArea[2]);
      if (!(area > 0.0) || !std::isfinite(area) || !(fanArea > 0.0))
      {
        return;
      }
      for (unsigned int d = 0; d < 3; ++d)
      {
        rec.m_Centroid[d] = weightedCentroid[d] / fanArea;
        rec.m_Normal[d] = sign * vectorArea[d] / area;
      }
      rec.m_Area = area;
      for (SizeValueType k = 0; k < n; ++k)
      {
        const double * a = v + 3 * k;
        const double * b = v + 3 * ((k + 1) % n);
        rec.m_EdgeLengthSum +=
          std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
      }
      rec.m_NumberOfEdges = static_cast<unsigned int>(n);
      rec.m_Valid = std::isfinite(rec.m_Normal[0]) && std::isfinite(rec.m_Normal[1]) &&
                    std::isfinite(rec.m_Normal[2]) && std::isfinite(rec.m_EdgeLengthSum);
    },
    nullptr);
  this->UpdateProgress(0.3f);

  // 3. Serial: reject tiny faces relative to the mean area; compact.
  double        areaSum = 0.0;
  SizeValueType validCount = 0;
  for (const auto & rec : faces)
  {
    if (rec.m_Valid)
    {
      areaSum += rec.m_Area;
      ++validCount;
    }
  }
  const double        minimumArea = (validCount > 0) ? m_RelativeAreaTolerance * areaSum / validCount : 0.0;
  std::vector<double> centroids;
  std::vector<double> normals;
  centroids.reserve(3 * validCount);
  normals.reserve(3 * validCount);
  m_FaceIds.reserve(validCount);
  m_FaceAreas.reserve(validCount);
  double                     edgeSum = 0.0;
  SizeValueType              edgeCount = 0;
  std::vector<SizeValueType> keptFaces; // index into offsets of each output point
  keptFaces.reserve(validCount);
  for (SizeValueType f = 0; f < numberOfFaces; ++f)
  {
    const MeshFaceRecord & rec = faces[f];
    if (!rec.m_Valid || rec.m_Area <= minimumArea)
    {
      ++m_NumberOfDegenerateFaces;
      continue;
    }
    keptFaces.push_back(f);
    for (unsigned int d = 0; d < 3; ++d)
    {
      centroids.push_back(rec.m_Centroid[d]);
      normals.push_back(rec.m_Normal[d]);
    }
    m_FaceIds.push_back(cellIds[f]);
    m_FaceAreas.push_back(rec.m_Area);
    edgeSum += rec.m_EdgeLengthSum;
    edgeCount += rec.m_NumberOfEdges;
  }
  faces.clear();
  faces.shrink_to_fit();
  const SizeValueType numberOfKept = m_FaceIds.size();
  if (numberOfKept == 0)
  {
    itkExceptionMacro("All " << numberOfFaces << " faces of the input mesh are degenerate (zero area, repeated vertex "
                             << "or non-finite normal).");
  }
  m_MeanEdgeLength = edgeSum / static_cast<double>(edgeCount);
  if (m_ComputeWindingPatches)
  {
    this->ComputeWindingPatches(keptFaces, offsets, vertexIds);
  }
  m_NumberOfSampledFaces = 0;
  m_EffectiveSampleSpacing = m_MaximumSampleSpacing < 0.0 ? 2.0 * m_MeanEdgeLength : m_MaximumSampleSpacing;
  if (m_EffectiveSampleSpacing > 0.0)
  {
    this->SampleFaces(keptFaces, offsets, vertexCoordinates.get(), centroids, normals);
  }
  const SizeValueType numberOfSamples = m_FaceIds.size();
  this->UpdateProgress(0.4f);

  // 4. Area-weighted normal smoothing over the faces within the radius.
  const double radius = (m_NormalSmoothingRadius < 0.0) ? 2.0 * m_MeanEdgeLength : m_NormalSmoothingRadius;
  if (radius > 0.0 && numberOfSamples > 1)
  {
    m_EffectiveNormalSmoothingRadius = radius;
    std::vector<double> smoothed;
    TubeVoteDetail::SmoothNormalsWithinRadius(centroids, normals, m_FaceAreas, radius, this->GetMultiThreader(), smoothed,
                                              this);
    normals.swap(smoothed);
  }
  this->UpdateProgress(0.9f);

  // 5. Output.
  OutputPointSetType * output = this->GetOutput();
  auto                 outPoints = OutputPointSetType::PointsContainer::New();
  auto                 outNormals = OutputPointSetType::PointDataContainer::New();
  outPoints->Reserve(numberOfSamples);
  outNormals->Reserve(numberOfSamples);
  for (SizeValueType i = 0; i < numberOfSamples; ++i)
  {
    OutputPointType  p;
    OutputNormalType n;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = static_cast<typename OutputPointType::ValueType>(centroids[3 * i + d]);
      n[d] = static_cast<typename OutputNormalType::ValueType>(normals[3 * i + d]);
    }
    outPoints->CastToSTLContainer()[i] = p; // not SetElement: a Modified() per point
    outNormals->CastToSTLContainer()[i] = n;
  }
  output->SetPoints(outPoints);
  output->SetPointData(outNormals);
  this->UpdateProgress(1.0f);
}

template <typename TInputMesh, typename TOutputPointSet>
void
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::ComputeWindingPatches(
  const std::vector<SizeValueType> &  keptFaces,
  const std::vector<SizeValueType> &  offsets,
  const std::vector<IdentifierType> & vertexIds)
{
  // Every boundary edge of every kept face, as (smaller vertex id, larger
  // vertex id, face, traversed from the smaller id). Sorted, the uses of one
  // edge are adjacent.
  struct EdgeUse
  {
    IdentifierType lo;
    IdentifierType hi;
    IdentifierType face; // output point index
    bool           forward;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(offsets.back());
  for (SizeValueType i = 0; i < keptFaces.size(); ++i)
  {
    const SizeValueType begin = offsets[keptFaces[i]];
    const SizeValueType n = offsets[keptFaces[i] + 1] - begin;
    for (SizeValueType k = 0; k < n; ++k)
    {
      const IdentifierType a = vertexIds[begin + k];
      const IdentifierType b = vertexIds[begin + (k + 1) % n];
      uses.push_back(EdgeUse{ std::min(a, b), std::max(a, b), i, a < b });
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse & x, const EdgeUse & y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.face < y.face);
  });
  // Two faces are consistently wound across an edge they alone share when
  // they traverse it in opposite directions.
  TubeVoteDetail::DisjointSets<IdentifierType> patches(keptFaces.size());
  for (std::size_t u = 0; u < uses.size();)
  {
    std::size_t end = u + 1;
    while (end < uses.size() && uses[end].lo == uses[u].lo && uses[end].hi == uses[u].hi)
    {
      ++end;
    }
    if (end - u == 2 && uses[u].face != uses[u + 1].face && uses[u].forward != uses[u + 1].forward)
    {
      patches.Union(uses[u].face, uses[u + 1].face);
    }
    u = end;
  }
  // Labels 0, 1, ... in the order of each patch's first face.
  m_WindingPatchIds.assign(keptFaces.size(), 0);
  std::vector<IdentifierType> labelOfRoot(keptFaces.size(), NumericTraits<IdentifierType>::max());
  for (IdentifierType i = 0; i < keptFaces.size(); ++i)
  {
    IdentifierType & label = labelOfRoot[patches.Find(i)];
    if (label == NumericTraits<IdentifierType>::max())
    {
      label = m_NumberOfWindingPatches++;
    }
    m_WindingPatchIds[i] = label;
  }
}

template <typename TInputMesh, typename TOutputPointSet>
void
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::SampleFaces(const std::vector<SizeValueType> & keptFaces,
                                                                    const std::vector<SizeValueType> & offsets,
                                                                    const double *              vertexCoordinates,
                                                                    std::vector<double> &       centroids,
                                                                    std::vector<double> &       normals)
{
  // Subdivisions of each fan triangle of each kept face: k = ceil(longest
  // edge / spacing), at most MaximumSubdivisions. A face all of whose
  // triangles need k = 1 keeps its one centroid sample.
  const SizeValueType        faces = keptFaces.size();
  const double               spacing = m_EffectiveSampleSpacing;
  std::vector<SizeValueType> first(faces + 1, 0); // CSR of the samples of each face
  std::vector<SizeValueType> triangleSplits;      // k per fan triangle, of the faces that split
  std::vector<SizeValueType> splitsBegin(faces + 1, 0);
  auto                       distance = [](const double * a, const double * b) {
    return std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
  };
  for (SizeValueType i = 0; i < faces; ++i)
  {
    const SizeValueType begin = offsets[keptFaces[i]];
    const SizeValueType n = offsets[keptFaces[i] + 1] - begin;
    const double *      v = &vertexCoordinates[3 * begin];
    SizeValueType       samples = 0;
    bool                split = false;
    const auto          mark = triangleSplits.size();
    for (SizeValueType t = 1; t + 1 < n; ++t)
    {
      const double longest =
        std::max({ distance(v, v + 3 * t), distance(v + 3 * t, v + 3 * (t + 1)), distance(v + 3 * (t + 1), v) });
      const auto k = static_cast<SizeValueType>(
        std::min<double>(static_cast<double>(m_MaximumSubdivisions), std::max(1.0, std::ceil(longest / spacing))));
      triangleSplits.push_back(k);
      samples += k * k;
      split = split || k > 1;
    }
    if (!split)
    {
      triangleSplits.resize(mark);
      samples = 1;
    }
    m_NumberOfSampledFaces += split ? 1 : 0;
    splitsBegin[i + 1] = triangleSplits.size();
    first[i + 1] = first[i] + samples;
  }
  if (m_NumberOfSampledFaces == 0)
  {
    return;
  }

  // The samples: the centroids of the k x k congruent sub-triangles of each
  // fan triangle (k(k+1)/2 upright, k(k-1)/2 inverted), each with the face's
  // normal, the sub-triangle's area, and the face's cell and patch. Faces
  // are independent: filled in parallel, each into its own slots.
  const SizeValueType         total = first[faces];
  if (m_MaximumNumberOfSamples > 0 && total > m_MaximumNumberOfSamples)
  {
    itkExceptionMacro("A sample spacing of " << spacing << " mm would cast " << total << " rays from the "
                                             << faces << " faces, over the limit of " << m_MaximumNumberOfSamples
                                             << ": use a larger sample spacing");
  }
  std::vector<double>         sampleCentroids(3 * total);
  std::vector<double>         sampleNormals(3 * total);
  std::vector<IdentifierType> sampleFaceIds(total);
  std::vector<double>         sampleAreas(total);
  std::vector<IdentifierType> samplePatches(m_WindingPatchIds.empty() ? 0 : total);
  this->GetMultiThreader()->ParallelizeArray(
    0,
    faces,
    [&](SizeValueType i) {
      SizeValueType out = first[i];
      auto          emit = [&](const double * c, double area) {
        for (unsigned int d = 0; d < 3; ++d)
        {
          sampleCentroids[3 * out + d] = c[d];
          sampleNormals[3 * out + d] = normals[3 * i + d];
        }
        sampleFaceIds[out] = m_FaceIds[i];
        sampleAreas[out] = area;
        if (!m_WindingPatchIds.empty())
        {
          samplePatches[out] = m_WindingPatchIds[i];
        }
        ++out;
      };
      if (splitsBegin[i + 1] == splitsBegin[i])
      {
        emit(&centroids[3 * i], m_FaceAreas[i]);
        return;
      }
      const SizeValueType begin = offsets[keptFaces[i]];
      const double *      v = &vertexCoordinates[3 * begin];
      for (SizeValueType t = 0; t < splitsBegin[i + 1] - splitsBegin[i]; ++t)
      {
        const double * a = v;
        const double * b = v + 3 * (t + 1);
        const double * c = v + 3 * (t + 2);
        const double   e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
        const double   e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
        const double   cross[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                  e1[0] * e2[1] - e1[1] * e2[0] };
        const auto     k = triangleSplits[splitsBegin[i] + t];
        const double   kk = static_cast<double>(k);
        const double   area =
          0.5 * std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]) / (kk * kk);
        for (SizeValueType p = 0; p < k; ++p)
        {
          for (SizeValueType q = 0; p + q < k; ++q)
          {
            for (const double shift : { 1.0 / 3.0, 2.0 / 3.0 })
            {
              if (shift > 0.5 && p + q + 1 >= k)
              {
                continue; // the inverted sub-triangles stop one row earlier
              }
              const double s1 = (static_cast<double>(p) + shift) / kk;
              const double s2 = (static_cast<double>(q) + shift) / kk;
              const double sample[3] = { a[0] + s1 * e1[0] + s2 * e2[0], a[1] + s1 * e1[1] + s2 * e2[1],
                                         a[2] + s1 * e1[2] + s2 * e2[2] };
              emit(sample, area);
            }
          }
        }
      }
    },
    nullptr);
  centroids.swap(sampleCentroids);
  normals.swap(sampleNormals);
  m_FaceIds.swap(sampleFaceIds);
  m_FaceAreas.swap(sampleAreas);
  m_WindingPatchIds.swap(samplePatches);
}

template <typename TInputMesh, typename TOutputPointSet>
void
MeshToOrientedPointsFilter<TInputMesh, TOutputPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Orientation: " << m_Orientation << std::endl;
  os << indent << "NormalSmoothingRadius: " << m_NormalSmoothingRadius << std::endl;
  os << indent << "RelativeAreaTolerance: " << m_RelativeAreaTolerance << std::endl;
  os << indent << "NumberOfDegenerateFaces: " << m_NumberOfDegenerateFaces << std::endl;
  os << indent << "NumberOfSkippedCells: " << m_NumberOfSkippedCells << std::endl;
  os << indent << "MeanEdgeLength: " << m_MeanEdgeLength << std::endl;
  os << indent << "EffectiveNormalSmoothingRadius: " << m_EffectiveNormalSmoothingRadius << std::endl;
  os << indent << "Number of faces output: " << m_FaceIds.size() << std::endl;
  os << indent << "ComputeWindingPatches: " << m_ComputeWindingPatches << std::endl;
  os << indent << "NumberOfWindingPatches: " << m_NumberOfWindingPatches << std::endl;
  os << indent << "MaximumSampleSpacing: " << m_MaximumSampleSpacing << std::endl;
  os << indent << "MaximumSubdivisions: " << m_MaximumSubdivisions << std::endl;
  os << indent << "MaximumNumberOfSamples: " << m_MaximumNumberOfSamples << std::endl;
  os << indent << "NumberOfSampledFaces: " << m_NumberOfSampledFaces << std::endl;
}

} // namespace itk

#endif
