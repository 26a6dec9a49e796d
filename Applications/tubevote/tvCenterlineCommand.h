/*=========================================================================
 *  TubeVote command line: `tubevote centerline`.
 *=========================================================================*/
#ifndef tvCenterlineCommand_h
#define tvCenterlineCommand_h

#include "itkCenterlineGraph.h"
#include "tvCenterlineGraphIO.h"
#include "tvUsageError.h"

#include <CLI/CLI.hpp>

#include <limits>
#include <stdexcept>
#include <string>

namespace tubevote
{
// UsageError (bad usage, exit code 2): tvUsageError.h (Modules/Pipeline).

/** Every option of `tubevote centerline`, with its default. Lengths in mm. */
struct CenterlineOptions
{
  std::string input;
  std::string inputVolume; // Slicer: --input-volume
  std::string inputModel;  // Slicer: --input-model
  double      rmax{ 0.0 };
  std::string outputDir;
  std::string runId; ///< --run-id: the run's name in every output file (default: MakeRunId())
  double      gridStep{ 0.0 };
  double      confidenceThreshold{ 0.5 };
  unsigned    minimumAccumulation{ 3 };
  std::string orientation{ "auto" };
  double      normalSmoothing{ -1.0 }; // < 0: max(2 x grid step, r_max / 10); 0: off
  double      sampleSpacing{ -1.0 };   // meshes, mm; < 0: 2 x grid step if finer than the mesh, else 0; 0: one ray per face
  double      dilation{ 0.0 };
  double      geodesicInterval{ 0.0 };
  std::string startRule{ "accumulation" };
  bool        noCleanup{ false };
  bool        noRefine{ false };
  bool        noMaps{ false };
  double      spurFactor{ 2.0 };
  double      gapFactor{ 4.0 };
  double      gapAngle{ 45.0 };
  double      minLength{ 0.0 };
  std::string referenceAxis{ "0,0,1" }; // --reference-axis X,Y,Z (angle column of branches.csv)
  std::string label;
  double      threshold{ std::numeric_limits<double>::quiet_NaN() };
  std::string inside{ "below" };
  double      sigma{ 0.0 };
  bool        nativeGrid{ false };
  unsigned    threads{ 0 };
  std::string maxMemory;
  bool        quiet{ false };
  // Explicit output paths (Slicer passes these); empty: in outputDir.
  std::string outputCurve;
  std::string outputModel;
  std::string outputAccumulation;
  std::string outputConfidence;
  std::string outputRadius;
  std::string labelmapOut;  // --labelmap-out: branch label map (volumes)
  std::string returnParameterFile;
  std::string processInformationAddress;
  bool        slicerProgress{ false };
  // --png: a picture of the input and the centerline (tvRender.h).
  std::string png;
  std::string pngView{ "auto" };
  std::string pngSize;
  // --report: the run's HTML page (tvReportCommand.h).
  bool report{ false };
};

/** Declares the options on the `centerline` subcommand. */
void
AddCenterlineOptions(CLI::App & command, CenterlineOptions & options);

/** Runs the command. Throws UsageError / InputError / itk::ExceptionObject
 * for bad usage or input (exit code 2) and anything else for other
 * failures (exit code 1). Returns 0. */
int
RunCenterline(const CenterlineOptions & options);

/** What a run of the command computed, kept in memory for a caller that
 * goes on with it (`--label all` merges the per-label graphs from these):
 * the pipeline's graph and the metadata written next to it in
 * centerline.json. The maps and points of the run are not kept. */
struct CenterlineRunResult
{
  itk::CenterlineGraph::Pointer graph;
  GraphFileMetadata             metadata;
};

/** RunCenterline(options), and on success \a result (if given) receives
 * the graph and metadata of the files written. Not for `--label all`. */
int
RunCenterline(const CenterlineOptions & options, CenterlineRunResult * result);

/** The Slicer Execution Model description printed by --xml. */
std::string
SlicerModuleDescription();
} // namespace tubevote

#endif
