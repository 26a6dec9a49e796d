/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphMeasurements_h
#define itkCenterlineGraphMeasurements_h

#include "itkCenterlineGraph.h"
#include "itkVector.h"

#include <iosfwd>
#include <vector>

namespace itk
{
/** What a branch end is: a vertex of degree 1 (Endpoint), of degree >= 3
 * (Junction), or a point of a closed chain with no node on it (Cycle: both
 * ends of such a branch are its lowest vertex). */
enum class BranchEndType
{
  Endpoint,
  Junction,
  Cycle
};

std::ostream &
operator<<(std::ostream & os, BranchEndType type);

/** One row per branch of CenterlineGraph::GetBranches(). Lengths in mm (the
 * graph's unit), curvature in 1/mm, angles in degrees. */
struct BranchMeasurement
{
  std::size_t                   Id{ 0 };          ///< index in GetBranches() order
  std::size_t                   ComponentId{ 0 }; ///< as GetConnectedComponents()
  int                           Label{ 0 };       ///< the Label of its component (ComponentSummary::Label)
  CenterlineGraph::VertexIdType StartVertex{ 0 };
  CenterlineGraph::VertexIdType EndVertex{ 0 };
  BranchEndType                 StartType{ BranchEndType::Endpoint };
  BranchEndType                 EndType{ BranchEndType::Endpoint };
  bool                          Closed{ false };        ///< StartVertex == EndVertex
  std::size_t                   NumberOfVertices{ 0 };  ///< distinct vertices (the seam counts once)
  double                        Length{ 0.0 };          ///< polyline length L
  double                        ChordLength{ 0.0 };     ///< C = |end - start|, 0 when closed
  double                        Tortuosity{ 0.0 };      ///< L / C; NaN when C == 0 (closed loops)
  double                        MeanRadius{ 0.0 };      ///< length-weighted (trapezoid) mean
  double                        MinimumRadius{ 0.0 };
  double                        MaximumRadius{ 0.0 };
  double                        StartRadius{ 0.0 };
  double                        EndRadius{ 0.0 };
  double                        MeanCurvature{ 0.0 };    ///< length-weighted mean of kappa_i (1/mm)
  double                        MaximumCurvature{ 0.0 }; ///< max of kappa_i (1/mm); pointwise, so noisy on uneven vertices
  Vector<double, 3>             ChordDirection{ 0.0 };   ///< (end - start) / C; zero when C == 0
  double                        AngleToReferenceAxis{ 0.0 }; ///< in [0, 90]; NaN when C == 0
};

/** One row per connected component (GetConnectedComponents() numbering). */
struct ComponentSummary
{
  std::size_t                  Id{ 0 };
  int                          Label{ 0 }; ///< most common vertex Label (ties: the smallest)
  std::size_t                  NumberOfVertices{ 0 };
  std::size_t                  NumberOfEdges{ 0 };
  std::size_t                  NumberOfBranches{ 0 };
  std::size_t                  NumberOfJunctions{ 0 }; ///< degree >= 3
  std::size_t                  NumberOfEndpoints{ 0 }; ///< degree 1
  std::size_t                  NumberOfCycles{ 0 };    ///< E - V + 1
  double                       TotalLength{ 0.0 };     ///< sum of edge lengths (mm)
  CenterlineGraph::PointType   BoundingBoxMinimum{ 0.0 }; ///< of the vertex positions (mm)
  CenterlineGraph::PointType   BoundingBoxMaximum{ 0.0 };
  double                       Volume{ 0.0 }; ///< sum over edges of pi rbar^2 l (mm^3)
};

/** \class CenterlineGraphMeasurements
 * \brief Per-branch geometry (length, tortuosity, radius, curvature,
 * orientation) and per-component summaries of a CenterlineGraph.
 *
 * Set the graph, optionally the reference axis, call Compute(), then read
 * GetBranchMeasurements() and GetComponentSummaries() (the results of the last
 * Compute(); empty before it). For a branch p_0 .. p_n (p_n = p_0 if closed),
 * with edge lengths l_k = |p_k - p_{k-1}| and vertex radii r_k:
 *  - L = sum l_k, C = |p_n - p_0|, tortuosity L / C (NaN if C == 0);
 *  - mean radius = sum l_k (r_{k-1} + r_k) / 2 / L (plain mean if L == 0);
 *  - curvature at an interior vertex, with turning angle theta_i between
 *    p_i - p_{i-1} and p_{i+1} - p_i:
 *      kappa_i = 2 sin(theta_i) / |p_{i+1} - p_{i-1}|,
 *    exact (1/R) for vertices equally spaced on a circle of radius R. The mean
 *    is weighted by (l_i + l_{i+1}) / 2. Interior vertices are 1 .. n-1 of an
 *    open branch and every vertex of a closed one (wrapping round the seam);
 *    a vertex with a zero-length edge or p_{i+1} == p_{i-1} is skipped. A
 *    branch with none gets curvature 0;
 *  - angle to the reference axis a: acos(|u . a| / |a|) in degrees, u the
 *    unit chord, i.e. the angle between undirected lines, in [0, 90].
 * A component's volume is sum over edges of pi ((r_a + r_b) / 2)^2 l; overlaps
 * at junctions are not removed. Isolated vertices have no branch but are a
 * component of their own (length and volume 0).
 *
 * MeasureBranches() and SummarizeComponents() are one-call shortcuts.
 *
 * \pre every vertex position is finite.
 * \sa CenterlineGraph::GetBranches, CenterlineGraph::GetConnectedComponents
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphMeasurements : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphMeasurements);

  using Self = CenterlineGraphMeasurements;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphMeasurements, Object);

  using GraphType = CenterlineGraph;
  using VectorType = Vector<double, 3>;
  using BranchMeasurementContainer = std::vector<BranchMeasurement>;
  using ComponentSummaryContainer = std::vector<ComponentSummary>;

  /** The graph to measure (required). */
  itkSetConstObjectMacro(Graph, GraphType);
  itkGetConstObjectMacro(Graph, GraphType);

  /** Axis the chord angles are measured to; any non-zero finite length
   * (normalised internally). Default: (0, 0, 1). */
  itkSetMacro(ReferenceAxis, VectorType);
  itkGetConstMacro(ReferenceAxis, VectorType);

  /** Measures every branch and component. Throws when there is no graph, the
   * reference axis is zero or not finite, or a position is not finite. */
  void
  Compute();

  const BranchMeasurementContainer &
  GetBranchMeasurements() const
  {
    return m_BranchMeasurements;
  }
  const ComponentSummaryContainer &
  GetComponentSummaries() const
  {
    return m_ComponentSummaries;
  }

protected:
  CenterlineGraphMeasurements();
  ~CenterlineGraphMeasurements() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  void
  VerifyPreconditions() const;

  GraphType::ConstPointer    m_Graph;
  VectorType                 m_ReferenceAxis;
  BranchMeasurementContainer m_BranchMeasurements;
  ComponentSummaryContainer  m_ComponentSummaries;
};

/** One call: the branch measurements of `graph` against `referenceAxis`. */
std::vector<BranchMeasurement>
MeasureBranches(const CenterlineGraph * graph, const Vector<double, 3> & referenceAxis);
std::vector<BranchMeasurement>
MeasureBranches(const CenterlineGraph * graph);

/** One call: the component summaries of `graph`. */
std::vector<ComponentSummary>
SummarizeComponents(const CenterlineGraph * graph);
} // namespace itk

#endif
