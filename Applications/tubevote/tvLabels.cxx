/*=========================================================================
 *  TubeVote command line: many labels per input.
 *
 *  `--label all` runs the whole volume pipeline once per non-zero label and
 *  merges the graphs, each vertex tagged with its label. Separate runs are
 *  simple and exact: no ray, dilation or bridge of one label can reach
 *  another, and each label gets its own automatic r_max. Each run writes
 *  its own folder and hands its graph and metadata back in memory; the
 *  merge is made from those, not from the files.
 *=========================================================================*/
#include "tvLabels.h"
#include "tvReportCommand.h"

#include "itkCenterlineGraphMeasurements.h"
#include "tvImageIO.h"
#include "itkImageRegionConstIterator.h"
#include "tvBranchTableIO.h"
#include "tvCenterlineGraphIO.h"
#include "tvForegroundRule.h"
#include "tvInputError.h"
#include "tvOutputTransaction.h"
#include "tvRunRecord.h"
#include "tvReturnParameters.h"
#include "tvWriteError.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

namespace tubevote
{
namespace fs = std::filesystem;

itk::Vector<double, 3>
ParseReferenceAxis(const std::string & text)
{
  itk::Vector<double, 3> axis;
  axis.Fill(0.0);
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "x" || lower == "y" || lower == "z")
  {
    axis[lower[0] - 'x'] = 1.0;
    return axis;
  }
  std::string spaced = text;
  std::replace_if(spaced.begin(), spaced.end(), [](char c) { return c == ',' || c == ';'; }, ' ');
  std::istringstream in(spaced);
  in.imbue(std::locale::classic());
  double      v[3];
  std::string rest;
  if (!(in >> v[0] >> v[1] >> v[2]) || (in >> rest))
  {
    throw UsageError("--reference-axis: expected X,Y,Z (three numbers) or x|y|z, got '" + text + "'");
  }
  for (unsigned int k = 0; k < 3; ++k)
    axis[k] = v[k];
  const double norm = axis.GetNorm();
  if (!(norm > 0.0) || !std::isfinite(norm))
  {
    throw UsageError("--reference-axis must be a non-zero finite vector, got '" + text + "'");
  }
  return axis;
}

int
RunCenterlineAllLabels(const CenterlineOptions & o)
{
  std::string input = !o.input.empty() ? o.input : o.inputVolume;
  if (input.empty() || (!o.input.empty() && !o.inputVolume.empty()) || !o.inputModel.empty())
  {
    throw UsageError("--label all needs one label map input (INPUT or --input-volume)");
  }
  if (!std::isnan(o.threshold))
  {
    throw UsageError("--label all and --threshold exclude each other");
  }
  if (!fs::exists(input))
  {
    throw InputError(input, "no such file");
  }
  const auto referenceAxis = ParseReferenceAxis(o.referenceAxis);
  // The checks of every volume read (tvImageIO.h): geometry, complete data.
  auto image = ReadImageFile<itk::Image<float, 3>>(input);
  const auto labels = FindLabels(image);
  if (labels.empty())
  {
    throw InputError(input, "the label map has no non-zero label");
  }
  image = nullptr;

  std::string outputDir = o.outputDir;
  if (outputDir.empty())
  {
    std::string stem = fs::path(input).filename().string();
    for (const std::string ext : { ".nii.gz", ".nrrd", ".nhdr", ".nii", ".mha", ".mhd" })
    {
      if (stem.size() > ext.size() && stem.compare(stem.size() - ext.size(), ext.size(), ext) == 0)
      {
        stem = stem.substr(0, stem.size() - ext.size());
        break;
      }
    }
    outputDir = stem + "_tubevote";
  }
  const bool quiet = o.quiet || o.slicerProgress || !o.returnParameterFile.empty();

  auto                                        merged = itk::CenterlineGraph::New();
  std::vector<std::pair<std::string, double>> extraction;
  std::vector<std::string>                    lines;
  GraphFileMetadata                           meta;
  double                                      rmaxUsed = 0.0; // the largest of the labels'
  for (const int label : labels)
  {
    CenterlineOptions sub = o;
    sub.input = input;
    sub.inputVolume.clear();
    sub.label = std::to_string(label);
    sub.outputDir = (fs::path(outputDir) / ("label-" + std::to_string(label))).string();
    sub.quiet = true;
    sub.slicerProgress = false;
    sub.returnParameterFile.clear();
    sub.processInformationAddress.clear();
    sub.outputCurve.clear();
    sub.outputModel.clear();
    sub.outputAccumulation.clear();
    sub.outputConfidence.clear();
    sub.outputRadius.clear();
    sub.labelmapOut.clear();
    std::ostringstream  line;
    CenterlineRunResult run;
    try
    {
      RunCenterline(sub, &run);
    }
    catch (const itk::ExceptionObject & e)
    {
      // e.g. no voxel passes the confidence threshold: a label too small to
      // have a centerline. Reported, the other labels go on.
      line << "  label " << label << ": no centerline (" << e.GetDescription() << ")";
      lines.push_back(line.str());
      extraction.emplace_back("labelsWithoutCenterline", 0.0);
      continue;
    }
    const GraphFileMetadata & labelMeta = run.metadata;
    const auto &              graph = run.graph;
    merged->Append(*graph);
    if (meta.numericParameters.empty())
    {
      meta = labelMeta;
      meta.timings.clear();
    }
    for (const auto & t : labelMeta.timings)
      meta.timings.emplace_back("label " + std::to_string(label) + ": " + t.first, t.second);
    for (const auto & p : labelMeta.numericParameters)
      if (p.first == "rmax")
      {
        meta.numericParameters.emplace_back("rmax.label" + std::to_string(label), p.second);
        rmaxUsed = std::max(rmaxUsed, p.second);
      }
    for (const auto & p : labelMeta.extraction)
    {
      // Counts add up; limits (the same for every label) are kept once.
      const bool isLimit = p.first.rfind("minimum", 0) == 0 || p.first.rfind("maximum", 0) == 0;
      auto it = std::find_if(extraction.begin(), extraction.end(), [&](const auto & q) { return q.first == p.first; });
      if (it == extraction.end())
        extraction.push_back(p);
      else if (!isLimit)
        it->second += p.second;
    }
    line << "  label " << label << ": " << graph->GetNumberOfComponents() << " components, "
         << graph->GetBranches().size() << " branches, " << std::fixed << std::setprecision(3)
         << graph->GetTotalLength() << " mm";
    lines.push_back(line.str());
  }
  // Count the labels that failed (the placeholder entries above).
  std::size_t failed = 0;
  extraction.erase(std::remove_if(extraction.begin(), extraction.end(),
                                  [&](const auto & p) {
                                    failed += p.first == "labelsWithoutCenterline";
                                    return p.first == "labelsWithoutCenterline";
                                  }),
                   extraction.end());
  if (failed == labels.size())
  {
    throw InputError(input, "no label has a centerline");
  }
  extraction.insert(extraction.begin(), { { "labels", static_cast<double>(labels.size()) },
                                          { "labelsWithoutCenterline", static_cast<double>(failed) } });
  meta.extraction = extraction;
  meta.numericParameters.erase(std::remove_if(meta.numericParameters.begin(), meta.numericParameters.end(),
                                              [](const auto & p) { return p.first == "label"; }),
                               meta.numericParameters.end());
  meta.textParameters.emplace_back("label", "all");
  for (unsigned int k = 0; k < 3; ++k)
    meta.referenceAxis[k] = referenceAxis[k];

  const auto branches = itk::MeasureBranches(merged, referenceAxis);
  {
    OutputTransaction tx(outputDir, OutputScope::Folder, o.runId);
    meta.run = MakeRunRecord(tx.GetRunId(), input);
    WriteCenterlineGraphJSON(*merged, tx.TemporaryPath("centerline.json"), meta);
    WriteCenterlineGraphVTP(*merged, tx.TemporaryPath("centerline.vtp"), meta.run.id);
    WriteCenterlineGraphMarkups(*merged, tx.TemporaryPath("centerline.mrk.json"), "LPS", meta.run.id);
    WriteCenterlineGraphSWC(*merged, tx.TemporaryPath("centerline.swc"), "mm", meta.run.id);
    WriteBranchTableCSV(branches, tx.TemporaryPath("branches.csv"));
    WriteComponentTableCSV(itk::SummarizeComponents(merged), tx.TemporaryPath("components.csv"));
    if (o.report) // every label's centerline on the volume's foreground
      WriteRunReport(outputDir, tx.TemporaryPath("centerline.json"), tx.TemporaryPath("report.html"), 40000);
    tx.Commit();
  }
  for (const auto * path : { &o.outputCurve, &o.outputModel })
  {
    if (path->empty())
      continue;
    const fs::path    target(*path);
    OutputTransaction tx(target.parent_path().empty() ? "." : target.parent_path().string());
    if (path == &o.outputCurve)
      WriteCenterlineGraphMarkups(*merged, tx.TemporaryPath(target.filename().string()), "LPS");
    else
      WriteCenterlineGraphVTP(*merged, tx.TemporaryPath(target.filename().string()));
    tx.Commit();
  }
  if (!o.returnParameterFile.empty())
  {
    const ReturnParameters values{ merged->GetNumberOfVertices(), branches.size(), merged->GetTotalLength(), rmaxUsed };
    errno = 0;
    if (!WriteReturnParameterFile(o.returnParameterFile, values))
      ThrowWriteError(o.returnParameterFile, errno, "cannot write the return parameters");
  }
  if (!quiet)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(3);
    s << "TubeVote centerline of " << input << ", every label (" << labels.size() << " labels, one run each)\n";
    for (const auto & l : lines)
      s << l << "\n";
    s << "  graph:       " << merged->GetNumberOfVertices() << " vertices, " << merged->GetNumberOfEdges()
      << " edges, " << branches.size() << " branches, " << merged->GetJunctions().size() << " junctions, "
      << merged->GetEndpoints().size() << " endpoints, " << merged->GetNumberOfComponents() << " components\n";
    s << "  length:      " << merged->GetTotalLength() << " mm\n";
    s << "  extraction: ";
    for (const auto & p : extraction)
      s << " " << p.first << " " << std::setprecision(0) << p.second << std::setprecision(3) << ";";
    s << "\n  outputs in " << fs::absolute(outputDir).lexically_normal().string() << "/ (per label: label-<L>/)\n";
    std::cout << s.str() << std::flush;
  }
  return 0;
}
} // namespace tubevote
