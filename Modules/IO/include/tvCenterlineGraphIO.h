/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvCenterlineGraphIO_h
#define tvCenterlineGraphIO_h

#include "itkCenterlineGraph.h"
#include "tvRunRecord.h"

#include <string>
#include <utility>
#include <vector>

namespace tubevote
{
/** Context written next to a graph in centerline.json.
 * - units: length unit of positions and radii ("mm");
 * - coordinateSystem: "LPS" (ITK physical space) or "RAS"; informative only,
 *   positions are written as they are in the graph;
 * - numericParameters / textParameters: run parameters, written in this
 *   order (numeric first) under "parameters". */
struct GraphFileMetadata
{
  std::string                                      units{ "mm" };
  std::string                                      coordinateSystem{ "LPS" };
  std::vector<std::pair<std::string, double>>      numericParameters;
  std::vector<std::pair<std::string, std::string>> textParameters;
  /** Axis of the "angleToReferenceAxis" of "branchMeasurements" (any
   * non-zero length). Default +z. Not read back. */
  double referenceAxis[3]{ 0.0, 0.0, 1.0 };
  /** What the extraction kept and dropped, and its limits (counts, mm),
   * written in this order under "extraction"; read back. */
  std::vector<std::pair<std::string, double>> extraction;
  /** Which run wrote the file (tvRunRecord.h), written under "run" when
   * its id is not empty; read back. */
  RunRecord run;
  /** The run's step timings (step name, seconds), written in this order
   * under "timings" as [{"step", "seconds"}] when not empty; read back. */
  std::vector<std::pair<std::string, double>> timings;
};

/** VTK XML polydata (.vtp).
 * - graph: the centerline graph; points = graph vertices, same ids;
 * - path: output file.
 * One polyline cell per branch (graph.GetBranches() order) and one vertex
 * cell per isolated vertex. Point data: Radius, Accumulation, Confidence
 * (double), Label (int). Cell data: BranchId (int; -1 on isolated vertices).
 * Field data: TubeVoteRunId (a string array of one value) when \a runId is
 * not empty (tvRunRecord.h). Throws InputError when the file cannot be
 * written. */
void
WriteCenterlineGraphVTP(const itk::CenterlineGraph & graph, const std::string & path,
                        const std::string & runId = std::string());

/** centerline.json: {"format", "units", "coordinateSystem", "vertices":
 * [{"id","position","radius","accumulation","confidence","label"}],
 * "edges": [[i,j]], "branches": [[ids]], "branchMeasurements": [{...}],
 * "components": [{...}], "parameters": {...}, "extraction": {...},
 * "summary": {...}}. "branches" lists the vertex ids of each branch;
 * "branchMeasurements" has one object per branch, same order (the rows of
 * branches.csv, see tvBranchTableIO.h), "components" one per connected
 * component (the rows of components.csv, with its "label"); "extraction"
 * only when metadata.extraction is not empty. Keys in a fixed order, doubles in shortest round-trip form, so the
 * same graph and metadata give byte-identical files.
 * - graph, path: as above; metadata: see GraphFileMetadata. */
void
WriteCenterlineGraphJSON(const itk::CenterlineGraph & graph,
                         const std::string &          path,
                         const GraphFileMetadata &    metadata = GraphFileMetadata());

/** Reads a file written by WriteCenterlineGraphJSON() (vertices and edges;
 * branches and summary are derived data and are not read). \a metadata, if
 * given, receives units, coordinate system and parameters. Throws
 * InputError on a missing/unparsable file, a missing or mistyped field, a
 * vertex id out of order, or an edge id out of range. */
itk::CenterlineGraph::Pointer
ReadCenterlineGraphJSON(const std::string & path, GraphFileMetadata * metadata = nullptr);

/** 3D Slicer markups JSON (.mrk.json, schema markups-schema-v1.0.3): one
 * "Curve" markup per branch, named "Branch <k>", control points at the
 * branch vertices and a "Radius" measurement with one value per control
 * point. Isolated vertices are not written.
 * - graph, path: as above;
 * - coordinateSystem: "LPS" (positions as in the graph) or "RAS" (x and y
 *   negated); anything else throws InputError;
 * - runId: when not empty, a top-level "tubevote": {"runId": ...} object
 *   (Slicer reads "@schema" and "markups" only). */
void
WriteCenterlineGraphMarkups(const itk::CenterlineGraph & graph,
                            const std::string &          path,
                            const std::string &          coordinateSystem = "LPS",
                            const std::string &          runId = std::string());

/** SWC ("id type x y z radius parent", ids from 1, parent -1 for a root).
 * One tree per connected component, rooted at its vertex of largest radius
 * (smallest id on ties), in breadth-first order (neighbours by increasing
 * id), so every parent line comes before its children. Edges that would
 * close a cycle are dropped and listed in a header line
 * "# cycles broken: N (edges dropped: i-j, ...)" with 0-based graph ids.
 * Type is 0 ("undefined" in the SWC standard: vessels are not neurites).
 * - graph, path: as above; units: written in the header ("mm");
 * - runId: when not empty, a header line "# run: <id>". */
void
WriteCenterlineGraphSWC(const itk::CenterlineGraph & graph, const std::string & path,
                        const std::string & units = "mm", const std::string & runId = std::string());

/** One SWC sample line. */
struct SWCRow
{
  long long id{ 0 };
  int       type{ 0 };
  double    position[3]{ 0.0, 0.0, 0.0 };
  double    radius{ 0.0 };
  long long parent{ -1 };
};

/** Reads an SWC file ('#' lines are comments; \a comments, if given,
 * receives them). Throws InputError on a missing file, a line without 7
 * values, a non-finite value, or a parent id that is not -1 nor a known id. */
std::vector<SWCRow>
ReadSWC(const std::string & path, std::vector<std::string> * comments = nullptr);

} // namespace tubevote

#endif
