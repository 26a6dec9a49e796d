/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvBranchLabelMap.h"

#include "itkImageRegionConstIteratorWithIndex.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tubevote
{
BranchLabelImageType::Pointer
MakeBranchLabelMap(const VolumeImageType *      volume,
                   const ForegroundRule &       rule,
                   const itk::CenterlineGraph & graph,
                   double                       reachFactor,
                   std::size_t *                unlabelled)
{
  auto labels = BranchLabelImageType::New();
  labels->CopyInformation(volume);
  labels->SetRegions(volume->GetLargestPossibleRegion());
  labels->Allocate(true);

  const auto box = ForegroundBoundingRegion(volume, rule);
  const auto branches = graph.GetBranches();
  if (branches.size() > std::numeric_limits<uint16_t>::max() - 1u)
  {
    throw std::length_error("the branch label map holds at most 65534 branches, the graph has " +
                            std::to_string(branches.size()));
  }
  if (box.GetNumberOfPixels() > 0 && !branches.empty())
  {
    // Best score (distance to the canal surface) so far, on the foreground box.
    auto best = VolumeImageType::New();
    best->CopyInformation(volume);
    best->SetRegions(box);
    best->Allocate();
    best->FillBuffer(std::numeric_limits<float>::infinity());

    const auto & spacing = volume->GetSpacing();
    const double diagonal = std::sqrt(spacing[0] * spacing[0] + spacing[1] * spacing[1] + spacing[2] * spacing[2]);
    const double fallbackRadius = 0.5 * std::min({ spacing[0], spacing[1], spacing[2] });
    using Point = itk::Point<double, 3>;

    for (std::size_t b = 0; b < branches.size(); ++b)
    {
      const auto & path = branches[b];
      const auto   value = static_cast<uint16_t>(b + 1);
      const std::size_t numberOfSegments = path.size() > 1 ? path.size() - 1 : 1;
      for (std::size_t s = 0; s < numberOfSegments; ++s)
      {
        const auto & va = graph.GetVertex(path[s]);
        const auto & vb = graph.GetVertex(path[std::min(s + 1, path.size() - 1)]);
        const Point  a = va.Position, bp = vb.Position;
        const double ra = va.Radius > 0.0 ? va.Radius : fallbackRadius;
        const double rb = vb.Radius > 0.0 ? vb.Radius : fallbackRadius;
        const double reach = reachFactor * std::max(ra, rb) + diagonal;
        // Reach box in index space: for an orthonormal direction a physical
        // offset R moves index k by at most R / spacing[k].
        itk::ContinuousIndex<double, 3> ca, cb;
        volume->TransformPhysicalPointToContinuousIndex(a, ca);
        volume->TransformPhysicalPointToContinuousIndex(bp, cb);
        itk::ImageRegion<3> visit;
        bool                empty = false;
        for (int k = 0; k < 3; ++k)
        {
          const double margin = reach / spacing[k];
          auto first = static_cast<itk::IndexValueType>(std::floor(std::min(ca[k], cb[k]) - margin));
          auto last = static_cast<itk::IndexValueType>(std::ceil(std::max(ca[k], cb[k]) + margin));
          first = std::max(first, box.GetIndex()[k]);
          last = std::min(last, box.GetIndex()[k] + static_cast<itk::IndexValueType>(box.GetSize()[k]) - 1);
          if (last < first)
          {
            empty = true;
            break;
          }
          visit.SetIndex(k, first);
          visit.SetSize(k, static_cast<itk::SizeValueType>(last - first + 1));
        }
        if (empty)
          continue;
        const itk::Vector<double, 3> ab = bp - a;
        const double                 ab2 = ab.GetSquaredNorm();
        itk::ImageRegionConstIteratorWithIndex<VolumeImageType> it(volume, visit);
        for (; !it.IsAtEnd(); ++it)
        {
          if (!rule.Inside(it.Get()))
            continue;
          const auto & idx = it.GetIndex();
          Point        p;
          volume->TransformIndexToPhysicalPoint(idx, p);
          const itk::Vector<double, 3> ap = p - a;
          const double t = ab2 > 0.0 ? std::min(1.0, std::max(0.0, (ap * ab) / ab2)) : 0.0;
          const double d = (ap - ab * t).GetNorm();
          const double r = ra + t * (rb - ra);
          if (d > reachFactor * r + diagonal)
            continue;
          const float score = static_cast<float>(d - r);
          float &     current = best->GetPixel(idx);
          if (score < current)
          {
            current = score;
            labels->SetPixel(idx, value);
          }
        }
      }
    }
  }
  if (unlabelled)
  {
    std::size_t count = 0;
    if (box.GetNumberOfPixels() > 0)
    {
      itk::ImageRegionConstIteratorWithIndex<VolumeImageType> it(volume, box);
      for (; !it.IsAtEnd(); ++it)
      {
        if (rule.Inside(it.Get()) && labels->GetPixel(it.GetIndex()) == 0)
          ++count;
      }
    }
    *unlabelled = count;
  }
  return labels;
}
} // namespace tubevote
