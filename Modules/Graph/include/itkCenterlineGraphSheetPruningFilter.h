/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSheetPruningFilter_h
#define itkCenterlineGraphSheetPruningFilter_h

#include "itkCenterlineGraphRayFilter.h"

namespace itk
{
/** \class CenterlineGraphSheetPruningFilter
 * \brief Removes the graph vertices that lie on the medial sheet where two
 * tubes touch, rather than on the axis of a tube.
 *
 * Where two tubes touch (an artery against a vein), the cross-section of
 * the union is a figure eight. The rays from the two cusps of its waist
 * cross the waist and meet there, so the waist line gets confident voxels
 * of its own, and the geodesic graph runs a path along it, parallel to the
 * two true axes and looping through them. Two facts tell such a vertex from
 * an axis vertex:
 * - its rays come from two opposite sides only. With T the mean of n n^T
 *   over the rays whose maximum is nearest to the vertex (n the unit ray
 *   direction), the vote spread lambda_2 / lambda_1 of T is near 0 on a
 *   sheet and near 1 on the axis of a tube, even a half-seen one (a
 *   half-cylinder gives 1; a quarter gives 0.2);
 * - it lies inside the tube of a thicker vertex u with a larger spread,
 *   |u - v| <= TubeScale x r_u + GridStep, that is far away along the graph:
 *   farther than PathRatio x (|u - v| + r_u), or not connected at all. (A
 *   thin branch leaving a thick parent is inside the parent's tube only near
 *   the junction, where the graph path between them is short.)
 * A vertex with both is a candidate. A sheet is a stretch: connected runs of
 * candidates at least MinimumSheetLength x r_u long are removed, with their
 * edges, and shorter runs (a junction's mixed region) stay. A vertex with too few rays
 * to tell (fewer than MinimumNumberOfRays) is kept, and so is every vertex
 * of a tree whose tubes do not touch. The later steps (foreground bridging,
 * endpoint extension) rejoin the two axes by one bridge and follow them to
 * their ends.
 *
 * Inputs: the graph (SetInput), the oriented points that cast the rays
 * (SetPointSet) and their maxima (SetRayMaxima), as for every
 * CenterlineGraphRayFilter. A ray is given to the vertex nearest to its
 * maximum when that lies within 1.5 x GridStep.
 *
 * Parameters (mm where they are lengths): GridStep, the vote's voxel size
 * (required); MinimumVoteSpread (default 0.15); MinimumNumberOfRays (default
 * 2); TubeScale (default 1.2); PathRatio (default 3); MinimumSheetLength
 * (default 2, in radii of u).
 *
 * The decision of each vertex reads only the input graph, so the result
 * does not depend on the vertex order or on the number of threads. The
 * remaining vertices keep their order and fields.
 *
 * \sa CenterlineGraphRayRefinementFilter, OrientedPointsToCenterlineGraphFilter
 * \ingroup TubeVoteGraph
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT CenterlineGraphSheetPruningFilter : public CenterlineGraphRayFilter<TPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphSheetPruningFilter);

  using Self = CenterlineGraphSheetPruningFilter;
  using Superclass = CenterlineGraphRayFilter<TPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphSheetPruningFilter, CenterlineGraphRayFilter);

  using typename Superclass::PointSetType;
  using typename Superclass::RayMaximumContainer;
  using typename Superclass::RayMaximumObjectType;
  using GraphType = CenterlineGraph;

  /** Voxel size of the vote, mm (required, > 0). Default 0 (unset). */
  itkSetMacro(GridStep, double);
  itkGetConstMacro(GridStep, double);
  /** A vertex whose rays' spread lambda_2 / lambda_1 is below this may be a
   * sheet vertex (in [0, 1]; 0 removes nothing). Default 0.15. */
  itkSetMacro(MinimumVoteSpread, double);
  itkGetConstMacro(MinimumVoteSpread, double);
  /** A vertex with fewer rays is always kept (>= 2). Default 2. */
  itkSetMacro(MinimumNumberOfRays, unsigned int);
  itkGetConstMacro(MinimumNumberOfRays, unsigned int);
  /** Inside u's tube means within TubeScale x r_u + GridStep of u
   * (dimensionless, > 0). Default 1.2. */
  itkSetMacro(TubeScale, double);
  itkGetConstMacro(TubeScale, double);
  /** Far along the graph means a graph path longer than PathRatio x
   * (|u - v| + r_u) (dimensionless, >= 1). Default 3. */
  itkSetMacro(PathRatio, double);
  itkGetConstMacro(PathRatio, double);

  /** Candidates go only as connected runs whose length (the sum of their
   * edges) is at least this many times the largest radius r_u of the tubes
   * they lie in (dimensionless, >= 0). Default 2. */
  itkSetMacro(MinimumSheetLength, double);
  itkGetConstMacro(MinimumSheetLength, double);

  /** After Update(): how many vertices were removed. */
  itkGetConstMacro(NumberOfRemovedVertices, SizeValueType);

protected:
  CenterlineGraphSheetPruningFilter();
  ~CenterlineGraphSheetPruningFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;

private:
  /** Per vertex: the spread lambda_2 / lambda_1 of its rays, or -1 when it
   * has fewer than MinimumNumberOfRays rays. */
  std::vector<double>
  ComputeVoteSpread(const CenterlineGraph & graph) const;

  /** Whether the graph path from v to u is longer than limit (or absent):
   * Dijkstra from v, stopped beyond limit. */
  static bool
  IsFartherAlongGraph(const CenterlineGraph &                         graph,
                      const std::vector<CenterlineGraph::VertexIdList> & adjacency,
                      CenterlineGraph::VertexIdType                     v,
                      CenterlineGraph::VertexIdType                     u,
                      double                                            limit);

  double        m_GridStep{ 0.0 };
  double        m_MinimumVoteSpread{ 0.15 };
  unsigned int  m_MinimumNumberOfRays{ 2 };
  double        m_TubeScale{ 1.2 };
  double        m_PathRatio{ 3.0 };
  double        m_MinimumSheetLength{ 2.0 };
  SizeValueType m_NumberOfRemovedVertices{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphSheetPruningFilter.hxx"
#endif

#endif
