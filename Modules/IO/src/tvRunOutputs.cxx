/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvRunOutputs.h"

#include "tvBranchTableIO.h"
#include "tvMapOnGridWriter.h"
#include "tvThicknessIO.h"

#include <cmath>
#include <future>

namespace tubevote
{
namespace
{
const char *
OrientationName(NormalOrientation orientation)
{
  switch (orientation)
  {
    case NormalOrientation::Winding:
      return "winding";
    case NormalOrientation::Outward:
      return "outward";
    case NormalOrientation::Inward:
      return "inward";
    default:
      return "auto";
  }
}
} // namespace

GraphFileMetadata
MakeRunMetadata(const PipelineResult & run, const PipelineParameters & parameters, const std::string & inputName)
{
  const PipelineSummary & summary = run.summary;
  GraphFileMetadata       meta;
  meta.units = "mm";
  meta.coordinateSystem = "LPS";
  meta.numericParameters = { { "rmax", summary.rmax },
                             { "accumulationDistance", summary.accumulationDistance },
                             { "gridStep", summary.gridStep },
                             { "confidenceThreshold", parameters.confidenceThreshold },
                             { "minimumAccumulation", static_cast<double>(parameters.minimumAccumulation) },
                             { "normalSmoothing", summary.normalSmoothing },
                             { "sampleSpacing", summary.sampleSpacing },
                             { "dilation", summary.dilation },
                             { "geodesicInterval", summary.geodesicInterval } };
  meta.textParameters = { { "input", inputName },
                          { "orientation", OrientationName(parameters.orientation) },
                          { "startRule",
                            parameters.startRule == GraphStartRule::MaximumRadius ? "radius" : "accumulation" },
                          { "cleanup", parameters.cleanup ? "on" : "off" },
                          { "refinement", parameters.refinement ? "on" : "off" } };
  // A volume's foreground rule (the report draws its boundary).
  if (!std::isnan(parameters.label))
    meta.numericParameters.emplace_back("label", parameters.label);
  if (!std::isnan(parameters.threshold))
  {
    meta.numericParameters.emplace_back("threshold", parameters.threshold);
    meta.textParameters.emplace_back("inside", parameters.insideBelow ? "below" : "above");
  }
  for (unsigned int k = 0; k < 3; ++k)
    meta.referenceAxis[k] = parameters.referenceAxis[k];
  meta.extraction = {
    { "centerlineVoxels", static_cast<double>(summary.centerlineVoxels) },
    { "minimumComponentSize", static_cast<double>(summary.minimumComponentSize) },
    { "maximumNumberOfComponents", static_cast<double>(summary.maximumNumberOfComponents) },
    { "componentsExtracted", static_cast<double>(summary.componentsExtracted) },
    { "componentsDroppedBySize", static_cast<double>(summary.componentsDroppedBySize) },
    { "minimumComponentLength", parameters.cleanup ? parameters.minLength : 0.0 },
    { "componentsDroppedByLength", static_cast<double>(summary.componentsDroppedByLength) },
    { "gapsBridged", static_cast<double>(summary.gapsBridged) },
    { "sheetVerticesRemoved", static_cast<double>(summary.sheetVerticesRemoved) },
    { "foregroundBridges", static_cast<double>(summary.foregroundBridges) },
    { "surfaceBridges", static_cast<double>(summary.surfaceBridges) },
    { "surfaceCenteredVertices", static_cast<double>(summary.surfaceCenteredVertices) },
    { "recoveredBranches", static_cast<double>(summary.recoveredBranches) },
    { "meshInsideMask", summary.meshInsideMask ? 1.0 : 0.0 },
    { "outputComponents", static_cast<double>(run.graph->GetNumberOfComponents()) }
  };
  return meta;
}

void
WriteRunFiles(const PipelineInput & input, const PipelineResult & run, const GraphFileMetadata & metadata,
              const RunOutputPaths & paths)
{
  const itk::CenterlineGraph & graph = *run.graph;
  // VTK's compressors are serial: the VTK files are written on their own
  // thread while the text files are written here.
  auto vtkTask = std::async(std::launch::async, [&]() {
    if (input.kind == PipelineInputKind::Mesh)
      WriteThicknessVTP(*input.mesh, run.thickness, paths.thickness, metadata.run.id);
    else
      WriteThicknessVTP(*run.points, run.thickness, paths.thickness, metadata.run.id);
    for (const auto & path : paths.graphVTP)
      WriteCenterlineGraphVTP(graph, path, metadata.run.id);
  });
  try
  {
    WriteCenterlineGraphJSON(graph, paths.json, metadata);
    if (!paths.markups.empty())
      WriteCenterlineGraphMarkups(graph, paths.markups.front(), "LPS", metadata.run.id);
    WriteCenterlineGraphSWC(graph, paths.swc, "mm", metadata.run.id);
    WriteBranchTableCSV(run.branches, paths.branches);
    WriteComponentTableCSV(run.components, paths.components);
    for (std::size_t k = 1; k < paths.markups.size(); ++k)
      WriteCenterlineGraphMarkups(graph, paths.markups[k], "LPS", metadata.run.id);
  }
  catch (...)
  {
    vtkTask.wait(); // the task reads `run` and `paths`
    throw;
  }
  vtkTask.get(); // rethrow its error, if any
}

void
WriteRunMaps(const PipelineMaps & maps, const itk::ImageBase<3> * grid, const std::string & accumulationPath,
             const std::string & confidencePath, const std::string & radiusPath, const std::string & runId)
{
  if (!accumulationPath.empty() && maps.accumulation)
    WriteMapOnGrid(maps.accumulation.GetPointer(), grid, accumulationPath, nullptr, runId);
  if (!confidencePath.empty() && maps.confidence)
    WriteMapOnGrid(maps.confidence.GetPointer(), grid, confidencePath, &maps.votedRegion, runId);
  if (!radiusPath.empty() && maps.radius)
    WriteMapOnGrid(maps.radius.GetPointer(), grid, radiusPath, &maps.votedRegion, runId);
}
} // namespace tubevote
