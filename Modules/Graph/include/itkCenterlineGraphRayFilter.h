/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphRayFilter_h
#define itkCenterlineGraphRayFilter_h

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraphToCenterlineGraphFilter.h"
#include "itkOrientedPointSet.h"
#include "itkSimpleDataObjectDecorator.h"

#include <array>
#include <limits>
#include <vector>

namespace itk
{
/** \class CenterlineGraphRayFilter
 * \brief Base of the graph filters that read the vote's rays: the oriented
 * points that cast them (input 1) and their maxima (input 2, output 3 of
 * AccumulationConfidenceImageFilter: ray i's maximum lies at
 * o_i + Distance_i n_i), and the shared first steps: checking the inputs'
 * contents and giving each ray to the vertex nearest to its maximum.
 *
 * Used by CenterlineGraphRayRefinementFilter and
 * CenterlineGraphSheetPruningFilter.
 *
 * \ingroup TubeVoteGraph
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT CenterlineGraphRayFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphRayFilter);

  using Self = CenterlineGraphRayFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkTypeMacro(CenterlineGraphRayFilter, CenterlineGraphToCenterlineGraphFilter);

  using PointSetType = TPointSet;
  using RayMaximumContainer = std::vector<RayMaximum, LazyZeroAllocator<RayMaximum>>;
  using RayMaximumObjectType = SimpleDataObjectDecorator<RayMaximumContainer>;

  /** The oriented points that cast the rays (required). */
  void
  SetPointSet(const PointSetType * points)
  {
    this->SetNthInput(1, const_cast<PointSetType *>(points));
  }
  const PointSetType *
  GetPointSet() const
  {
    return static_cast<const PointSetType *>(this->ProcessObject::GetInput(1));
  }

  /** One RayMaximum per point (required). */
  void
  SetRayMaxima(const RayMaximumObjectType * maxima)
  {
    this->SetNthInput(2, const_cast<RayMaximumObjectType *>(maxima));
  }
  const RayMaximumObjectType *
  GetRayMaxima() const
  {
    return static_cast<const RayMaximumObjectType *>(this->ProcessObject::GetInput(2));
  }

protected:
  CenterlineGraphRayFilter() { this->SetNumberOfRequiredInputs(3); }
  ~CenterlineGraphRayFilter() override = default;

  using PointDataContainerType = typename PointSetType::PointDataContainer;
  /** The owner of a ray that no vertex captures. */
  static constexpr std::size_t NoVertex = std::numeric_limits<std::size_t>::max();

  /** Throws unless the points have normals and one ray maximum each: known only once upstream has run. */
  void
  CheckInputContents(const PointSetType * points) const;
  /** The nearest vertex of each ray's maximum, NoVertex beyond the capture distance (mm) or for a ray not cast:
   * which rays see which vertex. Parallel, each ray writing its own slot. */
  std::vector<std::size_t>
  AssignRaysToVertices(const PointSetType *                     points,
                       const CenterlineGraph::VertexContainer & vertices,
                       double                                   capture) const;
  /** The unit direction of ray i; {0, 0, 0} for a zero or non-finite normal, which casts no ray. */
  static std::array<double, 3>
  UnitNormal(const PointDataContainerType * normals, SizeValueType i);
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphRayFilter.hxx"
#endif

#endif
