/*=========================================================================
 *  TubeVote command line: `tubevote centerline`.
 *
 *  Option parsing, file reading, one call of the library's pipeline
 *  (tubevote::RunPipeline, Modules/Pipeline: sources, orientation,
 *  smoothing, vote, graph, measurements), and the files, written to
 *  temporary names and renamed only when all of them are written.
 *=========================================================================*/
#include "tvCenterlineCommand.h"

#include "itkLazyZeroImageContainer.h"
#include "itkMultiThreaderBase.h"
#include "tvBranchLabelMap.h"
#include "tvBranchTableIO.h"
#include "tvCenterlineGraphIO.h"
#include "tvForegroundRule.h"
#include "tvImageIO.h"
#include "tvInputError.h"
#include "tvInputKind.h"
#include "tvInterrupt.h"
#include "tvIsotropicResampling.h"
#include "tvLabels.h"
#include "tvMapOnGridWriter.h"
#include "tvMemoryBudget.h"
#include "tvMeshIO.h"
#include "tvOutputTransaction.h"
#include "tvPipeline.h"
#include "tvPointCloudIO.h"
#include "tvProgress.h"
#include "tvRunOutputs.h"
#include "tvThicknessIO.h"
#include "tvRender.h"
#include "tvReportCommand.h"
#include "tvVolumeInput.h"
#include "tvReturnParameters.h"
#include "tvRunRecord.h"
#include "tvWriteError.h"

#include <cerrno>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace tubevote
{
namespace fs = std::filesystem;

namespace
{
double
ParseBytes(const std::string & text)
{
  std::size_t  used = 0;
  double       value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception &)
  {
    throw UsageError("--max-memory: cannot read '" + text + "' (use e.g. 8G, 512M or a number of bytes)");
  }
  std::string unit = Lower(text.substr(used));
  double      scale = 1.0;
  if (unit == "k" || unit == "kb" || unit == "kib")
    scale = 1024.0;
  else if (unit == "m" || unit == "mb" || unit == "mib")
    scale = 1024.0 * 1024.0;
  else if (unit == "g" || unit == "gb" || unit == "gib")
    scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "t" || unit == "tb" || unit == "tib")
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else if (!unit.empty() && unit != "b")
    throw UsageError("--max-memory: unknown unit '" + unit + "' in '" + text + "'");
  if (!(value > 0.0) || !std::isfinite(value))
  {
    throw UsageError("--max-memory must be positive, got '" + text + "'");
  }
  return value * scale;
}

/** Reads a triangle mesh into `in` (notes: what the reader skipped). */
void
ReadMeshInput(const std::string & path, StepReporter & steps, PipelineInput & in)
{
  steps.Begin("read mesh");
  MeshReadReport report;
  in.mesh = ReadTriangleMesh(path, &report);
  steps.End();
  if (report.numberOfDegenerateFaces > 0)
  {
    in.notes.push_back("skipped " + std::to_string(report.numberOfDegenerateFaces) + " degenerate faces");
  }
}

/** Reads a point cloud into `in`, with or without normals. */
void
ReadPointCloudInput(const std::string & path, StepReporter & steps, PipelineInput & in)
{
  steps.Begin("read points");
  PointCloudReadReport report;
  in.points = ReadPointCloud(path, &report);
  in.hasNormals = report.hasNormals;
  steps.End();
}

/** The pipeline's parameters from the options (same defaults). The label
 * and threshold, which apply to volumes only, are SetVolumeParameters'. */
PipelineParameters
ToPipelineParameters(const CenterlineOptions & o, const itk::Vector<double, 3> & referenceAxis, double budget)
{
  PipelineParameters p;
  p.rmax = o.rmax;
  p.gridStep = o.gridStep;
  p.confidenceThreshold = o.confidenceThreshold;
  p.minimumAccumulation = o.minimumAccumulation;
  p.orientation = o.orientation == "winding"   ? NormalOrientation::Winding
                  : o.orientation == "outward" ? NormalOrientation::Outward
                  : o.orientation == "inward"  ? NormalOrientation::Inward
                                               : NormalOrientation::Auto;
  p.normalSmoothing = o.normalSmoothing;
  p.sampleSpacing = o.sampleSpacing;
  p.dilation = o.dilation;
  p.geodesicInterval = o.geodesicInterval;
  p.startRule = o.startRule == "radius" ? GraphStartRule::MaximumRadius : GraphStartRule::MaximumAccumulation;
  p.cleanup = !o.noCleanup;
  p.refinement = !o.noRefine;
  p.spurFactor = o.spurFactor;
  p.gapFactor = o.gapFactor;
  p.gapAngle = o.gapAngle;
  p.minLength = o.minLength;
  p.referenceAxis = referenceAxis;
  p.sigma = o.sigma;
  p.nativeGrid = o.nativeGrid;
  p.threads = o.threads;
  p.memoryBudget = budget;
  p.keepMaps = false; // the map writer holds the maps it writes (PipelineMapsEvent)
  return p;
}

/** The rule of --label / --threshold / --inside. Throws UsageError for a
 * --label that is no number. */
ForegroundRule
ForegroundRuleFromOptions(const CenterlineOptions & o)
{
  ForegroundRule rule;
  if (!std::isnan(o.threshold))
  {
    rule.mode = ForegroundRule::Mode::Threshold;
    rule.threshold = o.threshold;
    rule.insideBelow = o.inside == "below";
  }
  else if (!o.label.empty())
  {
    rule.mode = ForegroundRule::Mode::Label;
    try
    {
      rule.label = static_cast<float>(std::stod(o.label));
    }
    catch (const std::exception &)
    {
      throw UsageError("--label: expected a number, got '" + o.label + "'");
    }
  }
  return rule;
}

/** Volumes: the foreground rule of --threshold / --inside / --label, which
 * the reading crops to. Throws UsageError for a --label that is no number
 * (ForegroundRuleFromOptions). */
void
SetVolumeParameters(const CenterlineOptions & o, PipelineParameters & p)
{
  const ForegroundRule rule = ForegroundRuleFromOptions(o);
  p.threshold = o.threshold;
  p.insideBelow = o.inside == "below";
  if (rule.mode == ForegroundRule::Mode::Label)
    p.label = std::stod(o.label);
}

/** Output files, grouped per folder, each folder one OutputTransaction:
 * the output folder's commits the whole folder (OutputScope::Folder), the
 * folders of explicit paths elsewhere each file. */
class Outputs
{
public:
  Outputs(std::string directory, std::string runId)
    : m_Directory(std::move(directory))
    , m_RunId(std::move(runId))
  {}
  /** True if `folder` is the output folder ("out", "out/" and "./out" are). */
  bool
  IsOutputFolder(const std::string & folder) const
  {
    auto normal = [](const std::string & path) {
      fs::path p = fs::absolute(path).lexically_normal();
      return p.filename().empty() ? p.parent_path() : p;
    };
    return normal(folder) == normal(m_Directory);
  }
  /** Temporary path for `name` in the output folder, or for an explicit
   * path when `explicitPath` is set. */
  std::string
  Path(const std::string & name, const std::string & explicitPath = std::string())
  {
    const fs::path target = explicitPath.empty() ? fs::path(m_Directory) / name : fs::path(explicitPath);
    const std::string folder = target.parent_path().empty() ? "." : target.parent_path().string();
    auto &            tx = m_Transactions[folder];
    if (!tx)
    {
      const OutputScope scope = IsOutputFolder(folder) ? OutputScope::Folder : OutputScope::Files;
      tx = std::make_unique<OutputTransaction>(folder, scope, m_RunId);
      if (!tx->GetStagingDirectory().empty())
      {
        for (const auto & file : tx->GetStagingFiles())
          RegisterTemporaryFile(file);
        RegisterTemporaryFile(tx->GetStagingDirectory()); // removed once empty
      }
    }
    const std::string tmp = tx->TemporaryPath(target.filename().string());
    RegisterTemporaryFile(tmp);
    m_Final.push_back(tx->FinalPath(target.filename().string()));
    return tmp;
  }
  void
  Commit()
  {
    for (auto & entry : m_Transactions)
    {
      entry.second->Commit();
    }
    ClearTemporaryFiles();
  }
  const std::vector<std::string> &
  GetFinalPaths() const
  {
    return m_Final;
  }

private:
  std::string                                               m_Directory;
  std::string                                               m_RunId;
  std::map<std::string, std::unique_ptr<OutputTransaction>> m_Transactions;
  std::vector<std::string>                                  m_Final;
};

ProgressStyle
ChooseStyle(const CenterlineOptions & o)
{
  if (o.slicerProgress || !o.returnParameterFile.empty() || !o.processInformationAddress.empty())
  {
    return ProgressStyle::Slicer;
  }
  if (o.quiet)
  {
    return ProgressStyle::Quiet;
  }
  return isatty(STDERR_FILENO) ? ProgressStyle::Bar : ProgressStyle::Lines;
}
} // namespace

void
AddCenterlineOptions(CLI::App & c, CenterlineOptions & o)
{
  c.add_option("input", o.input, "Input mesh (.off .ply .stl .obj .vtk .vtp), point cloud (.ply .xyz .txt .pts) or "
                                 "segmented volume (.nrrd .nhdr .nii .nii.gz .mha .mhd)");
  c.add_option("--input-volume,--inputVolume", o.inputVolume, "Input segmented volume (as INPUT; used by 3D Slicer)");
  c.add_option("--input-model,--inputModel", o.inputModel, "Input surface model (as INPUT; used by 3D Slicer)");
  c.add_option("--rmax", o.rmax, "Largest tube radius r_max, mm (required for meshes and point clouds; "
                                 "volumes: default 1.2 x largest inscribed ball)");
  c.add_option("--output-dir,--outputDir,-o", o.outputDir, "Output folder (default: ./<input stem>_tubevote)");
  c.add_option("--run-id", o.runId, "Name of the run in every output file, e.g. a workflow's job id: letters, digits, "
                                   "'.', '_', '-' (default: <UTC time>-<pid>-<16 random hex digits>)");
  c.add_option("--grid-step", o.gridStep, "Grid step, mm (default: mean edge length of a mesh, mean "
                                          "nearest-neighbour spacing of a cloud, coarser on a noisy cloud without normals; volumes use "
                                          "their own grid)");
  c.add_option("--confidence-threshold,--confidenceThreshold", o.confidenceThreshold, "Centerline voxels have confidence >= T, in [0, 1] (default 0.5)")
    ->check(CLI::Range(0.0, 1.0));
  c.add_option("--min-accumulation", o.minimumAccumulation, "Confidence is 0 where fewer rays cross a voxel (default 3)");
  c.add_option("--orientation", o.orientation, "Normal orientation: auto (vote per face or point), winding (meshes: "
                                               "one vote per consistently wound patch), outward (faces counter-"
                                               "clockwise seen from outside; cloud normals point out) or inward "
                                               "(default auto)")
    ->check(CLI::IsMember({ "auto", "winding", "outward", "inward" }));
  c.add_option("--sample-spacing", o.sampleSpacing, "Meshes: largest distance between the rays cast from one face, mm; "
                                                    "larger faces are subdivided (default: 2 x grid step when --grid-step "
                                                    "is finer than the mean edge, else 0: one ray per face)");
  c.add_option("--normal-smoothing", o.normalSmoothing, "Normal smoothing radius, mm (default: the larger of 2 x grid step and r_max / 10; 0 disables)");
  c.add_option("--dilation", o.dilation, "Dilation of the centerline voxels before the geodesic graph, mm (default 2 x grid step)");
  c.add_option("--geodesic-interval", o.geodesicInterval, "Geodesic interval between graph vertices, mm (default 3 x grid step)");
  c.add_option("--start-rule", o.startRule, "Start voxel of each component: accumulation (largest) or radius (largest) "
                                            "(default accumulation)")
    ->check(CLI::IsMember({ "accumulation", "radius" }));
  c.add_flag("--no-cleanup", o.noCleanup, "Keep the raw geodesic graph (no spur pruning, merging, bridging along the mask or the tube, smoothing)");
  c.add_flag("--no-refine", o.noRefine, "Keep the vertices at the centroids of their confident voxels (no move across the "
                                        "branch to the rays' least-squares centre, finer than the grid)");
  c.add_option("--spur-length", o.spurFactor, "Prune terminal branches shorter than this many radii (default 2)");
  c.add_option("--bridge-gap", o.gapFactor, "Bridge gaps up to this many radii between fragment ends (default 4)");
  c.add_option("--bridge-angle", o.gapAngle, "Largest angle of a bridge to its endpoint's direction, degrees (default 45)");
  c.add_option("--min-length", o.minLength, "Drop graph components shorter than this, mm (default 0: keep all)");
  c.add_option("--reference-axis", o.referenceAxis, "Axis X,Y,Z of the angle column of branches.csv (default 0,0,1: z)");
  c.add_option("--label", o.label, "Volumes: foreground is this label value (default: every non-zero voxel)");
  c.add_option("--threshold", o.threshold, "Volumes: foreground by threshold on the voxel value (level sets, float images)");
  c.add_option("--inside", o.inside, "With --threshold: inside is below or above the threshold (default below)")
    ->check(CLI::IsMember({ "below", "above" }));
  c.add_option("--sigma", o.sigma, "Volumes: Gaussian sigma of the gradient normals, mm (default one voxel diagonal)");
  c.add_flag("--native-grid,--nativeGrid", o.nativeGrid,
             "Volumes: vote on an anisotropic grid as it is (default: resample it to its finest spacing first; the "
             "maps then lie on that grid)");
  c.add_option("--threads", o.threads, "Number of threads (default: all cores)");
  c.add_option("--max-memory", o.maxMemory, "Memory budget, e.g. 8G or 512M (default 3/4 of physical memory)");
  c.add_flag("--quiet,-q", o.quiet, "No progress and no summary");
  c.add_flag("--no-maps", o.noMaps, "Skip accumulation/confidence/radius.nrrd in the output folder (--output-<map> still "
                                    "writes them): on a fine grid over a large object they are most of the run");
  c.add_option("--output-curve,--outputCurve", o.outputCurve, "Also write the branches as Slicer markups to this .mrk.json");
  c.add_option("--output-model,--outputModel", o.outputModel, "Also write the centerline polylines to this .vtp");
  c.add_option("--output-accumulation,--outputAccumulation", o.outputAccumulation, "Also write the accumulation map to this image file");
  c.add_option("--output-confidence,--outputConfidence", o.outputConfidence, "Also write the confidence map to this image file");
  c.add_option("--output-radius,--outputRadius", o.outputRadius, "Also write the radius map to this image file");
  c.add_option("--labelmap-out,--labelmapOut", o.labelmapOut, "Volumes: also write the branch label map (each foreground "
                                                              "voxel: 1 + id of its nearest branch) to this image file");
  c.add_option("--returnparameterfile", o.returnParameterFile, "Slicer: write the return values to this file");
  c.add_option("--processinformationaddress", o.processInformationAddress, "Slicer: process information (unused)");
  c.add_flag("--slicer-progress", o.slicerProgress, "Print progress as Slicer Execution Model XML on stdout");
  c.add_option("--png", o.png, "Also write a picture (input surface + centerline tubes coloured by radius) to this "
                               ".png (as `tubevote render`; starts Xvfb when there is no display)");
  c.add_flag("--report", o.report,
             "Also write report.html into the output folder: one self-contained HTML page with a 3-D view, "
             "the tables, plots and the run's record (as `tubevote report`)");
  c.add_option("--png-view", o.pngView, "View of --png: auto, +x, -x, +y, -y, +z, -z or iso (default auto)")
    ->check(CLI::IsMember({ "auto", "+x", "-x", "+y", "-y", "+z", "-z", "iso" }));
  c.add_option("--png-size", o.pngSize, "Size of --png, WIDTHxHEIGHT pixels (default: 1200 high, as wide as the shape needs)");
}

int
RunCenterline(const CenterlineOptions & o)
{
  return RunCenterline(o, nullptr);
}

int
RunCenterline(const CenterlineOptions & o, CenterlineRunResult * kept)
{
  // Every large image of the run (the reader's, the filters' working and
  // output images, the maps pasted for non-NRRD outputs) gets lazily mapped
  // zero pages: no serial memset of Allocate(true), and the first-touch
  // faults are spread over the threads that write, 2 MiB at a time.
  const itk::ScopedLazyZeroImageContainers lazyZeroImages;
  CheckRunId(o.runId);
  if (o.label == "all")
  {
    return RunCenterlineAllLabels(o); // tvLabels.cxx: one run per label, merged
  }
  const auto referenceAxis = ParseReferenceAxis(o.referenceAxis);
  std::string input = o.input;
  for (const std::string * alt : { &o.inputVolume, &o.inputModel })
  {
    if (!alt->empty())
    {
      if (!input.empty())
      {
        throw UsageError("give one input: INPUT, --input-volume or --input-model");
      }
      input = *alt;
    }
  }
  if (input.empty())
  {
    throw UsageError("no input file: tubevote centerline INPUT --rmax R (see --help)");
  }
  if (!fs::exists(input))
  {
    throw InputError(input, "no such file");
  }
  if (fs::is_directory(input))
  {
    throw InputError(input, "is a folder, not a file");
  }
  // The ranges of --rmax, --grid-step, --sample-spacing (the pipeline's own check).
  VerifyPipelineParameters(ToPipelineParameters(o, referenceAxis, 1.0));
  RenderOptions picture;
  if (!o.png.empty())
  {
    // Before the work: a bad size or no OpenGL at all fails at once.
    try
    {
      if (!o.pngSize.empty())
        ParseRenderSize(o.pngSize, picture);
      else
        picture.fitWidth = true;
    }
    catch (const std::invalid_argument & e)
    {
      throw UsageError(e.what());
    }
    picture.view = o.pngView;
    RequireOpenGL();
  }
  const double budget = o.maxMemory.empty() ? DefaultMemoryBudget() : ParseBytes(o.maxMemory);
  if (o.threads > 0)
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(o.threads);
    itk::MultiThreaderBase::SetGlobalMaximumNumberOfThreads(o.threads);
  }

  const InputKind kind = ClassifyInput(input);
  if (kind != InputKind::Volume && !o.labelmapOut.empty())
  {
    throw UsageError("--labelmap-out needs a segmented volume input");
  }
  if (kind != InputKind::Volume && !(o.rmax > 0.0))
  {
    throw UsageError("--rmax R (the largest tube radius, mm) is required for meshes and point clouds");
  }
  std::string outputDir = o.outputDir;
  if (outputDir.empty() && ChooseStyle(o) == ProgressStyle::Slicer)
  {
    // Under Slicer the explicit output paths matter; the rest goes aside.
    outputDir = (fs::temp_directory_path() / ("tubevote-" + std::to_string(::getpid()))).string();
  }
  if (outputDir.empty())
  {
    std::string stem = fs::path(input).filename().string();
    for (const char * ext : { ".nii.gz", ".mrk.json" })
    {
      if (EndsWith(Lower(stem), ext))
      {
        stem = stem.substr(0, stem.size() - std::string(ext).size());
      }
    }
    stem = fs::path(stem).stem().string();
    outputDir = stem + "_tubevote";
  }

  const ProgressStyle style = ChooseStyle(o);
  // Steps shown: reading, the pipeline's steps, writing.
  PipelineParameters parameters = ToPipelineParameters(o, referenceAxis, budget);
  StepReporter       steps(style, PipelineStepCount(kind, parameters) + 2);
  PipelineInput in;
  in.kind = kind;
  in.name = input;
  if (kind == InputKind::Mesh)
    ReadMeshInput(input, steps, in);
  else if (kind == InputKind::PointCloud)
    ReadPointCloudInput(input, steps, in);
  else
  {
    steps.Begin("read volume");
    SetVolumeParameters(o, parameters);
    // The branch label map and the picture need the voxel values; the run
    // itself only the foreground's mask.
    in = ReadVolumeInput(input, parameters, "--threshold X (and --inside below|above)",
                         !o.labelmapOut.empty() || !o.png.empty());
    steps.End();
  }

  // Maps of a volume cover the whole input, so that they overlay it: on its
  // grid, or on its isotropic counterpart where an anisotropic volume voted
  // (VoteGrid); the branch label map labels the input's own voxels. Meshes
  // and clouds: the map's own grid (tvMapOnGridWriter.h). A map asked for
  // in a format other than NRRD costs a zero image of the whole grid.
  const VolumeImageType::Pointer voteGrid = VoteGrid(in, parameters);
  const itk::ImageBase<3> *      mapGrid = voteGrid.GetPointer();
  // And the writers themselves: the pages of VTK's code and the writers'
  // buffers that the write step maps in (4.4 MB measured on a 2.6 M-voxel
  // cylinder, whose peak is that step's, 2.6 % above the estimate without it).
  constexpr double WritersBytes = 8.0 * 1024.0 * 1024.0;
  parameters.extraPeakBytes =
    WritersBytes + std::max(MapOnGridPeakBytes(mapGrid, { o.outputAccumulation, o.outputConfidence, o.outputRadius }),
                            MapOnGridPeakBytes(in.grid.GetPointer(), { o.labelmapOut }));

  // The run's id names its staging folder and is in every file it writes
  // (tvRunRecord.h); the input's checksum goes with it into centerline.json.
  const std::string runId = o.runId.empty() ? MakeRunId() : o.runId;
  Outputs           out(outputDir, runId);
  // `nonzero`: where the map can be nonzero, if known (the voted region).
  auto writeMap = [&](auto * image, const std::string & path, const itk::ImageRegion<3> * nonzero = nullptr) {
    WriteMapOnGrid(image, mapGrid, path, nonzero, runId);
  };
  // The pipeline reports its steps to the progress display, and the maps
  // once they are final (PipelineMapsEvent): they are written on their own
  // thread while the graph is extracted, cleaned and refined, so the run
  // takes the longer of the two and not their sum (Performance.md). The
  // paths are taken here, on the main thread; the task only writes, and
  // holds the maps. Were the graph to fail, the future's destructor waits
  // for the task before `out` removes the temporary files.
  auto              monitor = PipelineMonitor::New();
  std::future<void> mapsTask;
  monitor->AddObserver(PipelineStepEvent(), [&](const itk::EventObject &) {
    if (monitor->GetStepFilter())
      steps.Watch(monitor->GetStepFilter(), monitor->GetStepName());
    else
      steps.Begin(monitor->GetStepName());
  });
  monitor->AddObserver(PipelineStepEndEvent(), [&](const itk::EventObject &) { steps.End(); });
  monitor->AddObserver(PipelineMapsEvent(), [&](const itk::EventObject &) {
    const PipelineMaps maps = monitor->GetMaps();
    // Each map in the output folder (unless --no-maps), and again where
    // --output-<map> asks.
    auto pathsOf = [&](const char * name, const std::string & explicitPath) {
      std::vector<std::string> paths;
      if (!o.noMaps)
        paths.push_back(out.Path(name));
      if (!explicitPath.empty())
        paths.push_back(out.Path("", explicitPath));
      return paths;
    };
    const auto accumulationPaths = pathsOf("accumulation.nrrd", o.outputAccumulation);
    const auto confidencePaths = pathsOf("confidence.nrrd", o.outputConfidence);
    const auto radiusPaths = pathsOf("radius.nrrd", o.outputRadius);
    // The confidence and radius are zero outside the voted region: only it
    // is read (their other lazily mapped pages are never faulted in).
    mapsTask = std::async(std::launch::async, [=, &writeMap]() {
      auto writeAll = [&writeMap](auto * image, const std::vector<std::string> & paths,
                                  const itk::ImageRegion<3> * nonzero) {
        for (const auto & path : paths)
          writeMap(image, path, nonzero);
      };
      writeAll(maps.accumulation.GetPointer(), accumulationPaths, nullptr);
      writeAll(maps.confidence.GetPointer(), confidencePaths, &maps.votedRegion);
      writeAll(maps.radius.GetPointer(), radiusPaths, &maps.votedRegion);
    });
  });
  const PipelineResult run = RunPipeline(in, parameters, monitor);
  const PipelineSummary & summary = run.summary;
  const double            rmax = summary.rmax;
  const double            h = summary.gridStep;

  // Outputs.
  steps.Begin("write outputs");
  const itk::CenterlineGraph * result = run.graph;
  // The folder's files (tvRunOutputs.h, shared with the Python binding):
  // the paths are taken here, on the main thread, in this order.
  GraphFileMetadata meta = MakeRunMetadata(run, parameters, fs::path(input).filename().string());
  meta.run = MakeRunRecord(runId, input);
  // The steps so far (reading and the pipeline's; writing is still running).
  meta.timings = steps.GetTimes();
  RunOutputPaths          paths;
  paths.thickness = out.Path("thickness.vtp");
  paths.graphVTP.push_back(out.Path("centerline.vtp"));
  if (!o.outputModel.empty())
    paths.graphVTP.push_back(out.Path("", o.outputModel));
  paths.json = out.Path("centerline.json");
  paths.markups.push_back(out.Path("centerline.mrk.json"));
  paths.swc = out.Path("centerline.swc");
  paths.branches = out.Path("branches.csv");
  paths.components = out.Path("components.csv");
  if (!o.outputCurve.empty())
    paths.markups.push_back(out.Path("", o.outputCurve));
  WriteRunFiles(in, run, meta, paths);

  if (!o.labelmapOut.empty()) // volumes only (checked with the options)
  {
    // Each foreground voxel: 1 + its nearest branch (tvBranchLabelMap.h).
    const auto labels = MakeBranchLabelMap(in.volume, ForegroundRuleFromOptions(o), *result);
    WriteMapOnGrid(labels.GetPointer(), in.grid.GetPointer(), out.Path("", o.labelmapOut), nullptr, runId);
  }
  if (!mapsTask.valid())
    throw std::logic_error("the maps were not written: the confidence filter did not run");
  mapsTask.get();

  // Summary numbers.
  const std::size_t numberOfBranches = run.branches.size();
  const double      totalLength = result->GetTotalLength();
  double            rmin = std::numeric_limits<double>::infinity(), rlargest = 0.0;
  for (const auto & v : result->GetVertices())
  {
    rmin = std::min(rmin, v.Radius);
    rlargest = std::max(rlargest, v.Radius);
  }
  if (result->GetNumberOfVertices() == 0)
    rmin = 0.0;
  if (!o.returnParameterFile.empty())
  {
    const ReturnParameters values{ result->GetNumberOfVertices(), numberOfBranches, totalLength, rmax };
    errno = 0;
    if (!WriteReturnParameterFile(out.Path("", o.returnParameterFile), values))
      ThrowWriteError(o.returnParameterFile, errno, "cannot write the return parameters");
  }
  if (!o.png.empty())
  {
    std::ostringstream title;
    title << fs::path(input).filename().string() << ": " << numberOfBranches << " branches, "
          << result->GetJunctions().size() << " junctions, " << std::fixed << std::setprecision(0) << totalLength
          << " mm";
    picture.title = title.str();
    RenderRunPicture(in.mesh.GetPointer(), in.volume.GetPointer(),
                     VolumeSurfaceOptions{ o.label, o.threshold, o.inside == "below" },
                     kind == InputKind::PointCloud ? run.points.GetPointer() : nullptr, *result, picture,
                     out.Path("", o.png));
  }
  if (o.report)
  {
    // One of the run's files, from its centerline.json before the commit.
    WriteRunReport(outputDir, paths.json, out.Path("report.html"), 40000);
  }
  PauseForTesting("commit");
  out.Commit();
  steps.End();
  if (kept != nullptr)
  {
    kept->graph = run.graph;
    kept->metadata = meta;
  }

  if (style != ProgressStyle::Quiet && style != ProgressStyle::Slicer)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(3);
    s << "TubeVote centerline of " << input << "\n";
    for (const auto & note : summary.notes)
      s << "  note: " << note << "\n";
    s << "  points:      " << summary.numberOfPoints << " (grid step " << h << " mm, r_max " << rmax << " mm"
      << (summary.rmaxEstimated ? ", estimated" : "") << ")\n";
    const auto & size = summary.gridSize;
    s << "  grid:        " << size[0] << " x " << size[1] << " x " << size[2] << " voxels, "
      << summary.centerlineVoxels << " centerline voxels\n";
    s << "  graph:       " << result->GetNumberOfVertices() << " vertices, " << result->GetNumberOfEdges()
      << " edges, " << numberOfBranches << " branches, " << result->GetJunctions().size() << " junctions, "
      << result->GetEndpoints().size() << " endpoints, " << result->GetNumberOfComponents() << " components, "
      << result->GetNumberOfCycles() << " cycles\n";
    s << "  length:      " << totalLength << " mm\n";
    s << "  memory:      estimated peak " << std::setprecision(0) << summary.estimatedPeakBytes << " bytes, budget "
      << summary.memoryBudget << " bytes\n"
      << std::setprecision(3);
    s << "  radius:      " << rmin << " .. " << rlargest << " mm\n";
    if (!o.noCleanup)
    {
      s << "  clean-up:    " << summary.spursPruned << " spurs pruned, " << summary.junctionsMerged
        << " junctions merged, " << summary.gapsBridged << " gaps bridged, " << summary.componentsDroppedByLength
        << " short components dropped\n";
      if (summary.foregroundMask)
      {
        s << "  foreground:  " << summary.foregroundBridges << " components joined along the "
          << (summary.meshInsideMask ? "surface's inside" : "mask") << ", " << summary.recoveredBranches
          << " missed branches traced from the uncovered surface\n";
      }
      else if (summary.surfaceBridges > 0)
      {
        s << "  surface:     " << summary.surfaceBridges << " components joined: one piece of the surface votes for them\n";
      }
    }
    if (!o.noRefine)
    {
      s << "  refinement:  " << summary.verticesMoved << " vertices moved across their branch, median "
        << summary.medianDisplacement << " mm\n";
    }
    if (summary.componentsDroppedBySize > 0)
    {
      s << "  dropped:     " << summary.componentsDroppedBySize
        << " tiny clusters of centerline voxels (below the minimum component size)\n";
    }
    s << "  components:  " << result->GetNumberOfComponents() << " out; extracted " << summary.componentsExtracted
      << ", dropped " << summary.componentsDroppedBySize << " below " << summary.minimumComponentSize
      << " centerline voxels"
      << (summary.maximumNumberOfComponents > 0
            ? " or beyond the " + std::to_string(summary.maximumNumberOfComponents) + " largest"
            : std::string())
      << ", " << summary.componentsDroppedByLength << " shorter than " << o.minLength << " mm (--min-length)\n";
    s << "  time:       ";
    double total = 0.0;
    for (const auto & t : steps.GetTimes())
    {
      s << " " << t.first << " " << std::setprecision(2) << t.second << " s;";
      total += t.second;
    }
    s << " total " << total << " s\n";
    s << "  outputs in " << fs::absolute(outputDir).lexically_normal().string() << "/\n";
    std::cout << s.str() << std::flush;
  }
  return 0;
}
} // namespace tubevote
