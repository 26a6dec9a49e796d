/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvGraphMetrics_h
#define tvGraphMetrics_h

#include "itkCenterlineGraph.h"
#include "tvTubeTree.h"

#include <cstddef>
#include <iosfwd>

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

/** One-line summary, for test failure messages. */
std::ostream &
operator<<(std::ostream & os, const GraphMetrics & m);

} // namespace testing
} // namespace tubevote

#endif
