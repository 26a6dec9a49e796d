/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvGraphMetrics_h
#define tvGraphMetrics_h

#include "itkCenterlineGraph.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <array>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace tubevote
{
namespace testing
{
/** Options of EvaluateGraph. */
struct MetricOptions
{
  /** Sampling step along graph edges and along the truth axis (mm). 0 (the
   * default) means 0.25 x the smallest truth radius. */
  double Step{ 0.0 };
  /** A sample matches when its distance is <= Tolerance x the local truth
   * radius (the radius at the nearest truth axis point for a graph sample,
   * at the truth sample itself for recall). Default 0.5. */
  double Tolerance{ 0.5 };
  /** Truth samples closer than EndMargin (mm, Euclidean) to a free end of
   * the truth are left out of recall. The method can stop short of an open
   * end by up to about one radius, since rays from the last rings do not
   * cross; set EndMargin to ~ the end radius to ignore that. Default 0. */
  double EndMargin{ 0.0 };
};

/** What EvaluateGraph measures. Distances in mm. */
struct GraphMetrics
{
  /** Fraction of graph samples within tolerance of the truth axis. */
  double Precision{ 0.0 };
  /** Fraction of (kept) truth samples within tolerance of a graph edge. */
  double Recall{ 0.0 };
  /** Mean and max distance from the graph samples to the truth axis
   * (NaN when the graph has no vertex). */
  double MeanDistance{ 0.0 };
  double MaxDistance{ 0.0 };
  /** Mean over vertices of |r_vertex - r_truth| / r_truth, r_truth at the
   * nearest truth axis point (NaN when the graph has no vertex). */
  double MeanRelativeRadiusError{ 0.0 };

  std::size_t NumberOfGraphSamples{ 0 };
  std::size_t NumberOfTruthSamples{ 0 }; ///< after the EndMargin cut
  double      Step{ 0.0 };               ///< the step actually used

  /** Topology of the graph (CenterlineGraph's own definitions). */
  std::size_t NumberOfVertices{ 0 };
  std::size_t NumberOfEdges{ 0 };
  std::size_t NumberOfJunctions{ 0 };
  std::size_t NumberOfEndpoints{ 0 };
  std::size_t NumberOfComponents{ 0 };
  std::size_t NumberOfCycles{ 0 };
  double      GraphLength{ 0.0 };
  double      TruthLength{ 0.0 };
};

/** \brief Compares a centerline graph with the analytic truth.
 *
 * Graph samples are every vertex (once) plus points every Step mm inside each
 * edge; precision and the distance statistics are over them, against the
 * truth axis polylines. Truth samples are TubeTree::SampleAxis(Step); recall
 * counts those within tolerance of the graph, measured to its edges as
 * segments (and to isolated vertices). Brute force: O(samples x segments),
 * fine for the < 100k samples of the phantoms.
 *
 * An empty graph gets precision 0, recall 0 and NaN distances. Throws
 * std::invalid_argument on an empty truth, a negative step, tolerance or
 * end margin.
 */
GraphMetrics
EvaluateGraph(const itk::CenterlineGraph & graph, const TubeTree & truth, const MetricOptions & options = MetricOptions());

/** The truth axis as a CenterlineGraph: vertices every <= step mm along
 * each branch (radius = truth radius), consecutive vertices joined, branch
 * ends that meet at a node sharing one vertex, a closed branch closed on
 * itself. Every vertex is moved by `offset` (mm), e.g. to make a wrong graph.
 * Its topology is the truth's (junctions, endpoints, cycles). */
itk::CenterlineGraph::Pointer
MakeGraphFromTree(const TubeTree & truth, double step, const Vector3 & offset = Vector3(0.0));

/** Options of EvaluateTree. */
struct TreeMetricOptions
{
  /** Voxel size (mm) of the data the graph came from: radius classes,
   * tolerance floor, match radii and tip distances are in voxels of this
   * size. Default 0.5 mm. Must be > 0. */
  double VoxelSize{ 0.5 };
  /** A sample matches when its distance is <= max(Tolerance x r,
   * MinimumTolerance x VoxelSize), r the local truth radius (at the truth
   * sample for recall, at the nearest truth axis point for precision).
   * Defaults 0.5 and 0.5 voxel: the floor only acts below r = 1 voxel,
   * where half a radius is finer than the grid can place an axis. */
  double Tolerance{ 0.5 };
  double MinimumTolerance{ 0.5 };
  /** Sampling step along graph edges and the truth axis (mm). 0 (the
   * default) means min(0.25 x the smallest truth radius, 0.25 voxel). */
  double Step{ 0.0 };
  /** A graph junction (cluster) matches a truth junction within
   * max(MatchVoxels x VoxelSize, JunctionRadii x r0), r0 the parent's radius
   * at the node: the walls of the daughters part only about 1.5 r0
   * downstream of the node (for Murray angles), and a skeleton may put the
   * junction anywhere in that region. A graph free end matches a truth free
   * end within max(MatchVoxels x VoxelSize, the end's radius). Defaults 2
   * voxels and 2 radii. */
  double MatchVoxels{ 2.0 };
  double JunctionRadii{ 2.0 };
};

/** What EvaluateTree measures. Distances in mm; counts of free ends and
 * junctions follow CenterlineGraph (degree 1 and >= 3). */
struct TreeMetrics
{
  /** Upper bounds (voxels) of the radius classes < 1.5, [1.5, 2.5),
   * [2.5, 4], > 4 (the last class has none). */
  static constexpr std::array<double, 3> ClassBounds{ { 1.5, 2.5, 4.0 } };

  double Precision{ 0.0 };
  double Recall{ 0.0 };
  double F1{ 0.0 }; ///< 2 P R / (P + R), 0 when both are 0
  /** Missed truth samples of the thinnest class (< 1.5 voxels): within 3
   * voxels of a truth junction, else within 3 voxels of a free end, else
   * along a branch. */
  std::array<std::size_t, 3> ThinMisses{ { 0, 0, 0 } };
  /** Graph samples that match nothing, by where their nearest truth axis
   * point lies (the same three places). */
  std::array<std::size_t, 3> FalseSamples{ { 0, 0, 0 } };
  /** Recall per truth radius class (NaN for a class without samples) and
   * the number of truth samples in it. */
  std::array<double, 4>      ClassRecall{ { 0.0, 0.0, 0.0, 0.0 } };
  std::array<std::size_t, 4> ClassSamples{ { 0, 0, 0, 0 } };

  /** Connected components of the graph, and of the mask's foreground (face
   * connectivity) when a mask was given (0 otherwise). */
  std::size_t Components{ 0 };
  std::size_t MaskComponents{ 0 };

  /** Junction vertices of the graph, the clusters they form (vertices
   * within one local radius of each other are one junction), the truth's
   * junctions and how many of them a cluster matches (one to one). */
  std::size_t JunctionVertices{ 0 };
  std::size_t Junctions{ 0 };
  std::size_t TruthJunctions{ 0 };
  std::size_t MatchedJunctions{ 0 };
  /** Free ends of the graph and the truth, and how many truth ends a graph
   * end matches (one to one). */
  std::size_t Endpoints{ 0 };
  std::size_t TruthEndpoints{ 0 };
  std::size_t MatchedEndpoints{ 0 };
  /** Distance from every truth free end to the nearest graph free end:
   * mean, max and the fraction within 2 voxels (inf / 0 when the graph has
   * no free end). */
  double TipMean{ 0.0 };
  double TipMax{ 0.0 };
  double TipWithin2{ 0.0 };

  std::size_t NumberOfGraphSamples{ 0 };
  std::size_t NumberOfTruthSamples{ 0 };
  double      Step{ 0.0 };      ///< the step actually used (mm)
  double      VoxelSize{ 0.0 }; ///< as given (mm)
};

/** \brief Scores a centerline graph against a vessel-tree truth, per radius
 * class in voxels, with the tree's topology.
 *
 * Samples as in EvaluateGraph (graph: vertices and points every Step inside
 * the edges; truth: TubeTree::SampleAxis(Step)), with the tolerance
 * max(Tolerance r, MinimumTolerance voxel). Recall per class uses the radius
 * of the truth sample in voxels (r / VoxelSize).
 *
 * Junctions: each junction vertex gets a local radius, the larger of the
 * truth radius at its nearest axis point and its depth inside the truth
 * object (-CanalDistance; a vertex inside a thick parent takes the parent's
 * radius although a thin daughter's axis is nearer). Junction vertices
 * closer than the larger of their two local radii are linked, and the
 * connected groups are the clustered junctions (at their mean position).
 * Matching (junctions and endpoints alike): the pairs (truth node, graph
 * junction or end) closer than the match radius (TreeMetricOptions) are
 * taken greedily by increasing distance, each side used once.
 *
 * The graph's edges sit in a uniform grid for recall; precision and the
 * junction radii are brute force over the truth segments, so a 300-branch
 * tree against a 10k-edge graph takes about a second.
 *
 * An empty graph gets zero precision, recall and F1 and infinite tip
 * distances. Throws std::invalid_argument on an empty truth or a
 * non-positive voxel size, negative step, tolerances or match radius.
 */
TreeMetrics
EvaluateTree(const itk::CenterlineGraph & graph,
             const TubeTree &             truth,
             const TreeMetricOptions &    options = TreeMetricOptions(),
             const MaskImageType *        mask = nullptr);

/** The metrics as one line of "key value" pairs, in this order: f1
 * precision recall recall_lt1.5 recall_1.5_2.5 recall_2.5_4 recall_gt4
 * components mask_components junctions truth_junctions matched_junctions
 * endpoints truth_endpoints matched_endpoints tip_mean tip_max tip_within2
 * (no newline). */
std::string
FormatTreeMetrics(const TreeMetrics & m);

/** The same as a human-readable table (several lines). */
std::string
FormatTreeMetricsTable(const TreeMetrics & m);

/** One-line summary, for test failure messages. */
std::ostream &
operator<<(std::ostream & os, const GraphMetrics & m);

} // namespace testing
} // namespace tubevote

#endif
