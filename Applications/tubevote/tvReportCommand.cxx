/*=========================================================================
 *  TubeVote command line: `tubevote report` (see tvReportCommand.h).
 *=========================================================================*/
#include "tvReportCommand.h"

#include "tvInputError.h"
#include "tvUsageError.h"

#ifdef TUBEVOTE_WITH_REPORT
#  include "tvInterrupt.h"
#  include "tvOutputTransaction.h"
#  include "tvRender.h"
#  include "tvReportPage.h"

#  include <vtkPolyData.h>
#endif

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

namespace tubevote
{
namespace fs = std::filesystem;

CLI::App *
AddReportCommand(CLI::App & app, ReportCommandOptions & o)
{
  CLI::App * c = app.add_subcommand(
    "report", "One self-contained HTML page of a run: 3-D view of the surface and the centerline coloured by "
              "radius, branch and component tables, plots, parameters, timings and warnings");
  c->footer("Examples:\n"
            "  tubevote report scan_tubevote                 # writes scan_tubevote/report.html\n"
            "  tubevote report scan_tubevote -o scan.html\n"
            "The page opens offline in a web browser (three.js is inlined). The run's input surface is read "
            "again from where the run read it; if it is gone, the page shows the centerline only.");
  c->add_option("folder", o.folder, "The output folder of `tubevote centerline` (holds centerline.json)")->required();
  c->add_option("--output,-o", o.output, "Output HTML file (default: RUN_FOLDER/report.html)");
  c->add_option("--max-triangles", o.maximumTriangles,
                "Triangle budget of the displayed surface (decimated above it; default 40000)")
    ->check(CLI::Range(std::size_t{ 100 }, std::size_t{ 2000000 }));
  c->add_flag("--quiet,-q", o.quiet, "Print nothing on success");
  return c;
}

#ifdef TUBEVOTE_WITH_REPORT
namespace
{
std::size_t
WritePage(const RunFolder & run, const std::string & path, std::size_t maximumTriangles)
{
  std::string     note = run.inputNote;
  DisplaySurface  surface;
  if (!run.inputPath.empty())
  {
    // The surface as the run saw it: for a volume, the boundary of its
    // foreground (the label or threshold of the run, when it had one).
    VolumeSurfaceOptions volume;
    const auto           parameters = run.graph.value("parameters", nlohmann::json::object());
    // A number (--label 2); "all" (--label all): every non-zero voxel, the default.
    if (parameters.contains("label") && parameters["label"].is_number())
      volume.label = parameters["label"].dump();
    if (parameters.contains("threshold") && parameters["threshold"].is_number())
    {
      volume.threshold = parameters["threshold"].get<double>();
      volume.insideBelow = parameters.value("inside", std::string("below")) == "below";
    }
    try
    {
      vtkSmartPointer<vtkPolyData> polyData = ReadSurfaceForRender(run.inputPath, volume);
      surface = MakeDisplaySurface(polyData, maximumTriangles);
    }
    catch (const InputError & e)
    {
      note = std::string("the input could not be read again: ") + e.what();
    }
  }
  WriteReportPage(MakeReportData(run, surface.positions.empty() ? nullptr : &surface, note), path);
  return static_cast<std::size_t>(fs::file_size(path));
}

std::size_t
WriteReportFile(const std::string & folder, const std::string & output, std::size_t maximumTriangles)
{
  // Read (and checked) before a temporary is made in the output's folder.
  const RunFolder   run = ReadRunFolder(folder);
  const fs::path    target(output);
  OutputTransaction tx(target.parent_path().empty() ? "." : target.parent_path().string());
  const std::string tmp = tx.TemporaryPath(target.filename().string());
  RegisterTemporaryFile(tmp);
  const std::size_t bytes = WritePage(run, tmp, maximumTriangles);
  tx.Commit();
  ClearTemporaryFiles();
  return bytes;
}
} // namespace

std::size_t
WriteRunReport(const std::string & folder, const std::string & jsonPath, const std::string & path,
               std::size_t maximumTriangles)
{
  return WritePage(ReadRunFolder(folder, jsonPath), path, maximumTriangles);
}
#else
std::size_t
WriteRunReport(const std::string &, const std::string &, const std::string &, std::size_t)
{
  throw UsageError("this tubevote was built without the HTML report (TubeVote_BUILD_REPORT=OFF: three.js "
                   "could not be fetched from the npm registry at build time)");
}

namespace
{
std::size_t
WriteReportFile(const std::string & folder, const std::string & output, std::size_t maximumTriangles)
{
  return WriteRunReport(folder, folder, output, maximumTriangles);
}
} // namespace
#endif

int
RunReport(const ReportCommandOptions & o)
{
  const std::string output = o.output.empty() ? (fs::path(o.folder) / "report.html").string() : o.output;
  const auto        ext = fs::path(output).extension().string();
  if (ext != ".html" && ext != ".htm")
    throw UsageError("--output: the report is an HTML page, give a .html name (got '" + output + "')");
  const auto        start = std::chrono::steady_clock::now();
  const std::size_t bytes = WriteReportFile(o.folder, output, o.maximumTriangles);
  const double      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet)
  {
    std::cout << "wrote " << output << " (" << std::lround(bytes / 1024.0) << " KiB in " << std::round(seconds * 100) / 100
              << " s)" << std::endl;
  }
  return 0;
}
} // namespace tubevote
