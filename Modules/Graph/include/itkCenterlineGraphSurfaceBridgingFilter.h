/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSurfaceBridgingFilter_h
#define itkCenterlineGraphSurfaceBridgingFilter_h

#include "itkCenterlineGraphRayFilter.h"

#include <vector>

namespace itk
{
/** \class CenterlineGraphSurfaceBridgingFilter
 * \brief Joins the graph components that one connected piece of the input
 * surface votes for: a connected surface wraps a connected object, so its
 * centerline is one piece, whether or not the surface is closed.
 *
 * A mesh with holes or open ends bounds no inside, so the mask steps that
 * join a volume's graph along its foreground cannot run. Its connectivity
 * is still known: two graph components whose rays come from the same
 * face-connected piece of the mesh are parts of one tube network whose vote
 * broke (a thin branch whose confidence dips below the threshold, a
 * branch with a hole in its wall). On the hemibrain neuron at a 10-unit
 * grid the graph fell into 108 components, of which 107 were fragments of
 * thin branches 1.5-4 radii from the main one, while the mesh is one piece
 * plus specks (Validation.md).
 *
 * Steps:
 *  1. each ray goes to the vertex nearest to its maximum within
 *     1.5 x GridStep (CenterlineGraphRayFilter); a graph component's
 *     surface piece is the SurfaceLabels value held by most of its rays (the
 *     smallest on a tie); a component no ray reaches has none and is left
 *     alone;
 *  2. every vertex v looks for the nearest vertex w of another component
 *     of the same surface piece within MaximumGapFactor x r_v (a pair
 *     within that factor times the larger radius is found from its thicker
 *     end);
 *  3. these candidate edges, shortest first (ties by vertex ids), join
 *     components as in Kruskal's algorithm: an edge is added when its ends
 *     are still in different components, so no cycle is made.
 * Vertices are neither moved nor removed.
 *
 * Inputs: the graph (SetInput), the oriented points that cast the rays
 * (SetPointSet) and their maxima (SetRayMaxima), as for every
 * CenterlineGraphRayFilter, and SetSurfaceLabels: one label per point, the
 * face-connected piece of the surface it was sampled from (empty: nothing
 * is joined).
 *
 * Parameters (mm where they are lengths): GridStep, the vote's voxel size
 * (required); MaximumGapFactor, in radii of the thicker end (default 5;
 * at 5 the neuron's 108 components become 4, at 1000 one, with the same
 * precision and recall within 0.004).
 *
 * The searches run in parallel (MultiThreaderBase::ParallelizeArray), each
 * vertex writing its own slot; the joins are made serially in a fixed
 * order, so the result does not depend on the number of threads.
 *
 * \sa CenterlineGraphForegroundBridgingFilter (the same for a mask),
 *     CenterlineGraphGapBridgingFilter (endpoint-to-endpoint gaps)
 * \ingroup TubeVoteGraph
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT CenterlineGraphSurfaceBridgingFilter : public CenterlineGraphRayFilter<TPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphSurfaceBridgingFilter);

  using Self = CenterlineGraphSurfaceBridgingFilter;
  using Superclass = CenterlineGraphRayFilter<TPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphSurfaceBridgingFilter, CenterlineGraphRayFilter);

  using typename Superclass::PointSetType;
  using typename Superclass::RayMaximumContainer;
  using typename Superclass::RayMaximumObjectType;
  using GraphType = CenterlineGraph;
  using LabelContainer = std::vector<IdentifierType>;

  /** Voxel size of the vote, mm (required, > 0). Default 0 (unset). */
  itkSetMacro(GridStep, double);
  itkGetConstMacro(GridStep, double);
  /** Longest bridge, in radii of its thicker end (finite, > 0). Default 5. */
  itkSetMacro(MaximumGapFactor, double);
  itkGetConstMacro(MaximumGapFactor, double);

  /** The surface piece of each point (one per point of SetPointSet, or
   * empty). Default empty. */
  void
  SetSurfaceLabels(const LabelContainer & labels)
  {
    m_SurfaceLabels = labels;
    this->Modified();
  }
  const LabelContainer &
  GetSurfaceLabels() const
  {
    return m_SurfaceLabels;
  }

  /** After Update(): the number of bridges added. */
  itkGetConstMacro(NumberOfBridges, SizeValueType);

protected:
  CenterlineGraphSurfaceBridgingFilter() = default;
  ~CenterlineGraphSurfaceBridgingFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  static constexpr IdentifierType NoLabel = NumericTraits<IdentifierType>::max();

  /** Step 1: the surface piece of each graph component (NoLabel: none). */
  std::vector<IdentifierType>
  LabelComponents(const GraphType & graph, const std::vector<std::size_t> & component,
                  std::size_t numberOfComponents) const;

  /** A candidate bridge: its length and its ends (a < b). */
  struct Candidate
  {
    double                  length;
    CenterlineGraph::VertexIdType a;
    CenterlineGraph::VertexIdType b;
  };

  /** Step 2: each vertex's nearest vertex of another component of its
   * surface piece, within MaximumGapFactor x its radius. */
  std::vector<Candidate>
  FindCandidates(const GraphType & graph, const std::vector<std::size_t> & component,
                 const std::vector<IdentifierType> & componentLabel) const;

  double         m_GridStep{ 0.0 };
  double         m_MaximumGapFactor{ 5.0 };
  LabelContainer m_SurfaceLabels;
  SizeValueType  m_NumberOfBridges{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphSurfaceBridgingFilter.hxx"
#endif

#endif
