/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkPointCloudNormalEstimationFilter_hxx
#define itkPointCloudNormalEstimationFilter_hxx

#include "itkPointCloudNormalEstimationFilter.h"
#include "itkNanoflannPointAdaptor.h"

#include "itkFixedArray.h"
#include "itkImageRegion.h"
#include "itkMatrix.h"
#include "itkMultiThreaderBase.h"
#include "itkSymmetricEigenAnalysis.h"

#include <algorithm>
#include <cmath>

namespace itk
{
template <typename TInputPointSet, typename TOutputPointSet>
PointCloudNormalEstimationFilter<TInputPointSet, TOutputPointSet>::PointCloudNormalEstimationFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputPointSet, typename TOutputPointSet>
void
PointCloudNormalEstimationFilter<TInputPointSet, TOutputPointSet>::SetInput(const InputPointSetType * points)
{
  this->ProcessObject::SetNthInput(0, const_cast<InputPointSetType *>(points));
}

template <typename TInputPointSet, typename TOutputPointSet>
auto
PointCloudNormalEstimationFilter<TInputPointSet, TOutputPointSet>::GetInput() const -> const InputPointSetType *
{
  return itkDynamicCastInDebugMode<const InputPointSetType *>(this->GetPrimaryInput());
}

template <typename TInputPointSet, typename TOutputPointSet>
void
PointCloudNormalEstimationFilter<TInputPointSet, TOutputPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();

  if (m_NumberOfNeighbors < 3)
  {
    itkExceptionMacro("NumberOfNeighbors is " << m_NumberOfNeighbors << ": a plane needs at least 3.");
  }
  if (!(m_NeighborhoodRadius >= 0.0) || std::isinf(m_NeighborhoodRadius))
  {
    itkExceptionMacro("NeighborhoodRadius is " << m_NeighborhoodRadius
                                               << " mm: it must be finite and >= 0 (0 = use NumberOfNeighbors).");
  }
  const InputPointSetType * input = this->GetInput();
  if (input == nullptr)
  {
    itkExceptionMacro("The input is not a point set of type " << typeid(InputPointSetType).name() << '.');
  }
  const auto * points = input->GetPoints();
  if (points == nullptr || points->Size() < 3)
  {
    itkExceptionMacro("The input point set has " << (points ? points->Size() : 0)
                                                 << " points: normal estimation needs at least 3.");
  }
  for (auto it = points->Begin(); it != points->End(); ++it)
  {
    const auto & p = it.Value();
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!std::isfinite(static_cast<double>(p[d])))
      {
        itkExceptionMacro("Input point " << it.Index() << " has a non-finite coordinate: " << p << '.');
      }
    }
  }
}

template <typename TInputPointSet, typename TOutputPointSet>
void
PointCloudNormalEstimationFilter<TInputPointSet, TOutputPointSet>::GenerateData()
{
  const InputPointSetType * input = this->GetInput();
  const auto *              points = input->GetPoints();
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  m_NumberOfSkippedPoints = 0;
  m_MedianPlaneResidual = 0.0;
  m_PointIds.clear();

  // 1. Flatten coordinates (and orientation hints) in container order.
  const SizeValueType         n = points->Size();
  std::vector<double>         coordinates;
  std::vector<IdentifierType> ids;
  std::vector<double>         hints;
  coordinates.reserve(3 * n);
  ids.reserve(n);
  for (auto it = points->Begin(); it != points->End(); ++it)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      coordinates.push_back(static_cast<double>(it.Value()[d]));
    }
    ids.push_back(it.Index());
  }
  m_OrientedByInputNormals = false;
  if constexpr (InputHasVectorPixels)
  {
    const auto * data = input->GetPointData();
    if (m_UseInputNormals && data != nullptr && data->Size() > 0)
    {
      hints.resize(3 * n);
      bool complete = true;
      for (SizeValueType i = 0; i < n && complete; ++i)
      {
        InputPixelType hint;
        if (!data->GetElementIfIndexExists(ids[i], &hint))
        {
          complete = false;
          break;
        }
        for (unsigned int d = 0; d < 3; ++d)
        {
          hints[3 * i + d] = static_cast<double>(hint[d]);
        }
      }
      if (complete)
      {
        m_OrientedByInputNormals = true;
      }
      else
      {
        itkWarningMacro("Some input points carry no normal: orienting by the largest component instead.");
        hints.clear();
      }
    }
  }

  // 2. PCA per point, each point writing its own slot.
  TubeVoteDetail::FlatPointArrayAdaptor adaptor;
  adaptor.m_Coordinates = &coordinates;
  const TubeVoteDetail::FlatPointKdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  const bool                            useRadius = m_NeighborhoodRadius > 0.0;
  const double                          squaredRadius = m_NeighborhoodRadius * m_NeighborhoodRadius;
  const std::size_t                     k = std::min<std::size_t>(m_NumberOfNeighbors, n);
  std::vector<double>                   normals(3 * n, 0.0);
  std::vector<double>                   residuals(n, 0.0);
  std::vector<unsigned char>            valid(n, 0);

  ImageRegion<1> pointRegion;
  pointRegion.SetIndex(0, 0);
  pointRegion.SetSize(0, n);
  this->GetMultiThreader()->template ParallelizeImageRegion<1>(
    pointRegion,
    [&](const ImageRegion<1> & chunk) {
      using MatrixType = Matrix<double, 3, 3>;
      using EigenValuesType = FixedArray<double, 3>;
      SymmetricEigenAnalysis<MatrixType, EigenValuesType, MatrixType> eigen(3);
      eigen.SetOrderEigenValues(true);
      std::vector<std::pair<std::size_t, double>> matches;
      std::vector<std::size_t>                    knnIndices(k);
      std::vector<double>                         knnDistances(k);
      const nanoflann::SearchParams               params(32, 0.0F, false);
      const auto                                  first = static_cast<SizeValueType>(chunk.GetIndex(0));
      const SizeValueType                         last = first + chunk.GetSize(0);
      for (SizeValueType i = first; i < last; ++i)
      {
        const double * query = &coordinates[3 * i];
        std::size_t    found = 0;
        if (useRadius)
        {
          tree.radiusSearch(query, squaredRadius, matches, params);
          TubeVoteDetail::SortByIndex(matches);
          found = matches.size();
          knnIndices.resize(found);
          for (std::size_t m = 0; m < found; ++m)
          {
            knnIndices[m] = matches[m].first;
          }
        }
        else
        {
          knnIndices.resize(k);
          found = tree.knnSearch(query, k, knnIndices.data(), knnDistances.data());
          knnIndices.resize(found);
          std::sort(knnIndices.begin(), knnIndices.end());
        }
        if (found < 3)
        {
          continue;
        }
        double mean[3] = { 0.0, 0.0, 0.0 };
        for (const std::size_t j : knnIndices)
        {
          for (unsigned int d = 0; d < 3; ++d)
          {
            mean[d] += coordinates[3 * j + d];
          }
        }
        for (double & m : mean)
        {
          m /= static_cast<double>(found);
        }
        MatrixType covariance;
        covariance.Fill(0.0);
        for (const std::size_t j : knnIndices)
        {
          const double r[3] = { coordinates[3 * j] - mean[0],
                                coordinates[3 * j + 1] - mean[1],
                                coordinates[3 * j + 2] - mean[2] };
          for (unsigned int a = 0; a < 3; ++a)
          {
            for (unsigned int b = 0; b < 3; ++b)
            {
              covariance[a][b] += r[a] * r[b];
            }
          }
        }
        EigenValuesType values;
        MatrixType      vectors;
        eigen.ComputeEigenValuesAndVectors(covariance, values, vectors);
        if (!(values[2] > 0.0) || !(values[1] > 1e-8 * values[2]))
        {
          continue; // coincident or collinear neighbourhood: no plane
        }
        double       nrm[3] = { vectors[0][0], vectors[0][1], vectors[0][2] };
        const double length = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (!(length > 0.0) || !std::isfinite(length))
        {
          continue;
        }
        double flip = 1.0 / length;
        double hintDot = 0.0;
        if (!hints.empty())
        {
          hintDot = nrm[0] * hints[3 * i] + nrm[1] * hints[3 * i + 1] + nrm[2] * hints[3 * i + 2];
        }
        if (hintDot != 0.0 && std::isfinite(hintDot))
        {
          flip = (hintDot < 0.0) ? -flip : flip;
        }
        else
        {
          unsigned int largest = 0;
          for (unsigned int d = 1; d < 3; ++d)
          {
            largest = (std::abs(nrm[d]) > std::abs(nrm[largest])) ? d : largest;
          }
          flip = (nrm[largest] < 0.0) ? -flip : flip;
        }
        for (unsigned int d = 0; d < 3; ++d)
        {
          normals[3 * i + d] = flip * nrm[d];
        }
        residuals[i] = std::sqrt(std::max(0.0, values[0]) / static_cast<double>(found));
        valid[i] = 1;
      }
    },
    nullptr);
  this->UpdateProgress(0.9f);

  // 3. Output the points with a well-defined normal, in input order.
  auto outPoints = OutputPointSetType::PointsContainer::New();
  auto outNormals = OutputPointSetType::PointDataContainer::New();
  const auto kept = static_cast<SizeValueType>(std::count(valid.begin(), valid.end(), 1));
  if (kept == 0)
  {
    itkExceptionMacro("None of the " << n << " input points has a planar neighbourhood (all coincident or collinear"
                                     << (useRadius ? ", or fewer than 3 points within NeighborhoodRadius" : "")
                                     << ").");
  }
  std::vector<double> keptResiduals;
  keptResiduals.reserve(kept);
  for (SizeValueType i = 0; i < n; ++i)
  {
    if (valid[i])
    {
      keptResiduals.push_back(residuals[i]);
    }
  }
  auto middle = keptResiduals.begin() + keptResiduals.size() / 2;
  std::nth_element(keptResiduals.begin(), middle, keptResiduals.end());
  m_MedianPlaneResidual = *middle;
  outPoints->Reserve(kept);
  outNormals->Reserve(kept);
  m_PointIds.reserve(kept);
  SizeValueType out = 0;
  for (SizeValueType i = 0; i < n; ++i)
  {
    if (!valid[i])
    {
      ++m_NumberOfSkippedPoints;
      continue;
    }
    OutputPointType  p;
    OutputNormalType nv;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = static_cast<typename OutputPointType::ValueType>(coordinates[3 * i + d]);
      nv[d] = static_cast<typename OutputNormalType::ValueType>(normals[3 * i + d]);
    }
    outPoints->SetElement(out, p);
    outNormals->SetElement(out, nv);
    m_PointIds.push_back(ids[i]);
    ++out;
  }
  OutputPointSetType * output = this->GetOutput();
  output->SetPoints(outPoints);
  output->SetPointData(outNormals);
  this->UpdateProgress(1.0f);
}

template <typename TInputPointSet, typename TOutputPointSet>
void
PointCloudNormalEstimationFilter<TInputPointSet, TOutputPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfNeighbors: " << m_NumberOfNeighbors << std::endl;
  os << indent << "NeighborhoodRadius: " << m_NeighborhoodRadius << std::endl;
  os << indent << "UseInputNormals: " << m_UseInputNormals << std::endl;
  os << indent << "NumberOfSkippedPoints: " << m_NumberOfSkippedPoints << std::endl;
  os << indent << "MedianPlaneResidual: " << m_MedianPlaneResidual << std::endl;
  os << indent << "OrientedByInputNormals: " << m_OrientedByInputNormals << std::endl;
}

} // namespace itk

#endif
