/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphRayRefinementFilter_h
#define itkCenterlineGraphRayRefinementFilter_h

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraphRayFilter.h"
#include "itkOrientedPointSet.h"
#include "itkSimpleDataObjectDecorator.h"

#include <array>
#include <limits>
#include <vector>

namespace itk
{
/** \class CenterlineGraphRayRefinementFilter
 * \brief Moves each vertex of a centerline graph across its branch to the
 * point nearest, in the least-squares sense, to the rays that voted there:
 * a centerline finer than the grid.
 *
 * The geodesic graph places a vertex at the centroid of confident voxels,
 * so its position is quantised by the grid: up to half a voxel diagonal off
 * the axis, which is most of the radius of a tube a few voxels wide. The
 * rays themselves are not quantised. The rays of a tube's wall all pass
 * through its axis, so the point nearest to them is the axis point.
 *
 * Inputs: the graph (SetInput), the oriented points that cast the rays
 * (SetPointSet; origin o_i, inward normal n_i) and their maxima
 * (SetRayMaxima, output 3 of AccumulationConfidenceImageFilter: a ray's
 * maximum lies at o_i + Distance_i n_i).
 *
 * - Every ray whose maximum lies within CaptureDistance of a vertex is given
 *   to its nearest vertex (nanoflann).
 * - A vertex of degree 1 or 2 with at least MinimumNumberOfRays rays, and
 *   tangent t (along its edge, or between its two neighbours), moves to
 *   x = p + y with y perpendicular to t, minimising
 *     sum_i w_i |(I - n_i n_i^T)(x - o_i)|^2,
 *   the weighted squared distances from x to the ray lines. The weights are
 *   Cauchy weights w_i = 1 / (1 + (d_i / c)^2) of the distance d_i from the
 *   previous solution to ray i, c = CaptureDistance / 2, over
 *   NumberOfIterations rounds (the first with w_i = 1), so that the rays of
 *   a neighbouring branch hardly pull. The 2 x 2 problem is solved by
 *   truncated least squares: a direction whose weight (eigenvalue) is below
 *   MinimumDirectionWeight x sum_i w_i is left alone, so that a vertex whose
 *   rays are nearly parallel (a one-sided scan) moves across them but does
 *   not slide along them; the other directions are solved exactly.
 * - The move, capped at MaximumDisplacement, is scaled by
 *   1 / (1 + (RayCentreNoise x r / GridStep)^2),
 *   r the vertex radius: an inverse-variance blend of the two estimates, as
 *   the rays' centre errs by about RayCentreNoise x r (noisy normals, with
 *   the radius as lever arm) and the barycentre by about a grid step. So a
 *   tube a few voxels wide moves nearly all the way, and a thick tube on a
 *   fine grid, whose barycentre is already good, hardly moves.
 * - SmoothingIterations Jacobi sweeps then average each moved vertex's
 *   displacement with its moved neighbours', projected back across the
 *   branch.
 * - Junctions (degree >= 3), isolated vertices and vertices with too few
 *   rays keep their position.
 * - The topology, the radii and every other vertex field are unchanged.
 *
 * All vertices move at once, from the input positions: the result does not
 * depend on the vertex order or on the number of threads.
 *
 * Distances are in mm. CaptureDistance and MaximumDisplacement default to 0,
 * which means 2 x GridStep and 1 x GridStep: GridStep (the voxel size of the
 * vote, mm) must then be set. OrientedPointsToCenterlineGraphFilter sets it
 * from its accumulation grid.
 *
 * \sa ConfidenceToCenterlineGraphFilter, OrientedPointsToCenterlineGraphFilter
 * \ingroup TubeVoteGraph
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT CenterlineGraphRayRefinementFilter : public CenterlineGraphRayFilter<TPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphRayRefinementFilter);

  using Self = CenterlineGraphRayRefinementFilter;
  using Superclass = CenterlineGraphRayFilter<TPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphRayRefinementFilter, CenterlineGraphRayFilter);

  using typename Superclass::PointSetType;
  using typename Superclass::RayMaximumContainer;
  using typename Superclass::RayMaximumObjectType;
  using GraphType = CenterlineGraph;
  using VertexIdType = GraphType::VertexIdType;

  /** Voxel size of the vote, mm; the scale of the automatic distances.
   * Default 0 (unset). */
  itkSetMacro(GridStep, double);
  itkGetConstMacro(GridStep, double);

  /** Rays whose maximum lies farther than this from every vertex are not
   * used, mm. Default 0: 2 x GridStep. */
  itkSetMacro(CaptureDistance, double);
  itkGetConstMacro(CaptureDistance, double);
  double
  GetEffectiveCaptureDistance() const
  {
    return m_CaptureDistance > 0.0 ? m_CaptureDistance : 2.0 * m_GridStep;
  }

  /** Largest move of a vertex, mm. Default 0: 1 x GridStep. */
  itkSetMacro(MaximumDisplacement, double);
  itkGetConstMacro(MaximumDisplacement, double);
  double
  GetEffectiveMaximumDisplacement() const
  {
    return m_MaximumDisplacement > 0.0 ? m_MaximumDisplacement : m_GridStep;
  }

  /** A vertex with fewer rays stays where it is. Default 3. */
  itkSetMacro(MinimumNumberOfRays, unsigned int);
  itkGetConstMacro(MinimumNumberOfRays, unsigned int);

  /** Directions across the branch whose eigenvalue is below this fraction
   * of the total ray weight are not moved along (dimensionless, in [0, 1]).
   * Default 0.05. */
  itkSetMacro(MinimumDirectionWeight, double);
  itkGetConstMacro(MinimumDirectionWeight, double);

  /** Reweighted least-squares rounds (>= 1). Default 3. */
  itkSetMacro(NumberOfIterations, unsigned int);
  itkGetConstMacro(NumberOfIterations, unsigned int);

  /** Sweeps that average each moved vertex's displacement with those of
   * its moved neighbours (Jacobi), each result projected back across the
   * branch: less jitter along the branch, without the shrinking of a
   * Laplacian smoothing of the positions. Default 2. */
  itkSetMacro(SmoothingIterations, unsigned int);
  itkGetConstMacro(SmoothingIterations, unsigned int);

  /** Expected error of the rays' centre as a fraction of the radius, set
   * against a grid step for the barycentre (dimensionless, >= 0; 0: full
   * moves). Default 0.2. */
  itkSetMacro(RayCentreNoise, double);
  itkGetConstMacro(RayCentreNoise, double);

  /** After Update(): the vertices moved, and their median move (mm). */
  itkGetConstMacro(NumberOfMovedVertices, SizeValueType);
  itkGetConstMacro(MedianDisplacement, double);

protected:
  CenterlineGraphRayRefinementFilter();
  ~CenterlineGraphRayRefinementFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using typename Superclass::PointDataContainerType;
  using Superclass::NoVertex;
  struct RayGroups;
  struct Displacements;
  struct BranchFrame;

  // The steps of GenerateData, in order.
  // CheckInputContents, then AssignRaysToVertices (CenterlineGraphRayFilter), then:
  /** The rays of each vertex, in ray order (a counting sort), so that each vertex's sums run in a fixed order. */
  static RayGroups
  GroupRaysByVertex(const std::vector<std::size_t> & owner, std::size_t numberOfVertices);
  /** The move across its branch of each vertex of degree 1 or 2 with enough rays, from the input positions only. */
  Displacements
  FitDisplacements(const PointSetType *                         points,
                   const RayGroups &                            groups,
                   const GraphType::VertexContainer &           vertices,
                   const std::vector<GraphType::VertexIdList> & adjacency,
                   double                                       capture,
                   double                                       maximumMove) const;
  /** Smooths the moves along the branches (SmoothingIterations Jacobi sweeps), keeping them across the tangent. */
  void
  SmoothDisplacements(const std::vector<GraphType::VertexIdList> & adjacency, Displacements & displacements) const;
  /** Moves the output's vertices; returns the length of each move, for the statistics. */
  static std::vector<double>
  ApplyDisplacements(const Displacements & displacements, GraphType * output);

  // Helpers of the steps.
  /** The branch frame from neighbour a to b; false when they coincide (no tangent). */
  static bool
  MakeBranchFrame(const GraphType::PointType & a, const GraphType::PointType & b, BranchFrame & frame);
  /** The in-plane move (e1, e2 coordinates) of vertex v at p that brings it closest to its rays (IRLS, Cauchy). */
  std::array<double, 2>
  FitInPlane(const PointSetType *         points,
             const RayGroups &            groups,
             std::size_t                  v,
             const GraphType::PointType & p,
             const BranchFrame &          frame,
             double                       cauchy,
             double                       maximumMove) const;
  /** Solves H y = g (2 x 2) along the eigen-directions of H above the threshold only: the others are not observed. */
  static std::array<double, 2>
  SolveTruncated(double h00, double h01, double h11, double g0, double g1, double threshold);
  /** The median (upper, for an even count), 0 for none. */
  static double
  Median(std::vector<double> values);

  double        m_GridStep{ 0.0 };
  double        m_CaptureDistance{ 0.0 };
  double        m_MaximumDisplacement{ 0.0 };
  unsigned int  m_MinimumNumberOfRays{ 3 };
  double        m_MinimumDirectionWeight{ 0.05 };
  unsigned int  m_NumberOfIterations{ 3 };
  unsigned int  m_SmoothingIterations{ 2 };
  double        m_RayCentreNoise{ 0.2 };
  SizeValueType m_NumberOfMovedVertices{ 0 };
  double        m_MedianDisplacement{ 0.0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphRayRefinementFilter.hxx"
#endif

#endif
