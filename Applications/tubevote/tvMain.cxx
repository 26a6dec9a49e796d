/*=========================================================================
 *  TubeVote command line.
 *
 *  tubevote centerline INPUT --rmax R [options]   centerline graph and maps
 *  tubevote render [SURFACE] CENTERLINE -o out.png   picture (tvRenderCommand.h)
 *  tubevote report RUN_FOLDER [-o report.html]       HTML page (tvReportCommand.h)
 *  tubevote --version
 *
 *  Exit codes: 0 success; 2 bad usage or bad input (one line on stderr);
 *  3 the environment stopped the run: disk full, an output folder missing
 *  or not writable (one line on stderr); 1 any other (internal) failure;
 *  130 interrupted.
 *=========================================================================*/
#include "tvCenterlineCommand.h"
#include "tvRenderCommand.h"
#include "tvReportCommand.h"
#include "tvEnvironmentError.h"
#include "tvInputError.h"
#include "tvInterrupt.h"
#include "tvOutputTransaction.h"
#include "tvVersion.h"

#include "itkMacro.h"

#include <vtkSMPTools.h>

#include <CLI/CLI.hpp>

#include <iostream>

#if defined(__GLIBC__)
#  include <malloc.h>
#endif

namespace
{
int
Fail(int code, const std::string & message)
{
  // Files being written are named as the files they were to become.
  std::cerr << "tubevote: error: " << tubevote::OneLineMessage(tubevote::NameStagedFilesAsFinal(message)) << std::endl;
  return code;
}
} // namespace

int
main(int argc, char ** argv)
{
  tubevote::InstallInterruptHandler();
  // VTK only reads and writes files here (the work runs on ITK's pool). Its
  // TBB backend would start a second thread pool on the first writer's
  // array-range pass: 40-60 ms of a 0.8 s run on a 100k-face mesh
  // (Performance.md), for ranges of a few thousand values.
  vtkSMPTools::SetBackend("Sequential");
#if defined(__GLIBC__)
  // glibc gives blocks of 128 KiB and more their own mapping by default
  // (the threshold then grows with the blocks freed), and returns them to
  // the kernel on free: each step's arrays of a few MB are faulted in again,
  // page by page. Reusing the freed heap instead removed 4,000 of the
  // 38,000 page faults of the 100k-face benchmark and about 6 % of its CPU
  // time (Performance.md, eighth round). Blocks of 32 MiB and more (images,
  // large inputs) still get their own mapping, and free heap above 128 MiB
  // is still returned.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  // One arena for all threads: each worker thread's own arena kept what it
  // freed, where the next step's allocations on another thread could not
  // reuse it, and the run's peak grew past its memory estimate
  // (tvMemoryBudget.h), which counts what the run holds. 512^3 benchmark:
  // 207 MB against 183 MB with one arena, at the same speed (the threads
  // allocate little inside their loops; Performance.md).
  mallopt(M_ARENA_MAX, 1);
#endif
  CLI::App app{ "TubeVote " TUBEVOTE_VERSION ": centerline, radius and branching graph of tubular shapes from "
                "meshes, point clouds and segmented volumes, by confidence vote in a normal-accumulation map "
                "(Kerautret et al., ICPR 2016).",
                "tubevote" };
  app.set_version_flag("--version", std::string("tubevote ") + TUBEVOTE_VERSION);
  const char * const exitCodes =
    "Exit codes: 0 success; 2 bad input or usage; 3 the environment stopped the run (disk full, an output "
    "folder missing or not writable); 1 an internal error; 130 interrupted. Errors are one line on stderr.";
  app.footer(exitCodes);
  app.require_subcommand(0, 1);
  bool topXml = false;
  app.add_flag("--xml", topXml, "Print the 3D Slicer module description of `centerline` and exit");

  tubevote::CenterlineOptions options;
  bool                        xml = false;
  CLI::App *                  centerline =
    app.add_subcommand("centerline", "Centerline graph with radius, and the accumulation, confidence, radius and "
                                     "thickness maps");
  centerline->footer(exitCodes);
  centerline->add_flag("--xml", xml, "Print the 3D Slicer Execution Model description and exit");
  tubevote::AddCenterlineOptions(*centerline, options);
  tubevote::RenderCommandOptions renderOptions;
  CLI::App *                     render = tubevote::AddRenderCommand(app, renderOptions);
  tubevote::ReportCommandOptions reportOptions;
  CLI::App *                     report = tubevote::AddReportCommand(app, reportOptions);

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp & e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForAllHelp & e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForVersion & e)
  {
    return app.exit(e);
  }
  catch (const CLI::ParseError & e)
  {
    return Fail(2, e.what());
  }

  if (topXml || xml)
  {
    std::cout << tubevote::SlicerModuleDescription();
    return 0;
  }
  if (!centerline->parsed() && !render->parsed() && !report->parsed())
  {
    std::cerr << app.help() << std::flush;
    return Fail(2, "no command given: use `tubevote centerline INPUT --rmax R`");
  }
  try
  {
    if (render->parsed())
      return tubevote::RunRender(renderOptions);
    if (report->parsed())
      return tubevote::RunReport(reportOptions);
    return tubevote::RunCenterline(options);
  }
  catch (const tubevote::UsageError & e)
  {
    return Fail(2, e.what());
  }
  catch (const tubevote::EnvironmentError & e)
  {
    return Fail(3, e.what());
  }
  catch (const tubevote::InputError & e)
  {
    return Fail(2, e.what());
  }
  catch (const itk::ExceptionObject & e)
  {
    // The filters check their input and throw with a message naming it.
    return Fail(2, e.GetDescription());
  }
  catch (const std::bad_alloc &)
  {
    return Fail(1, "out of memory: lower --max-memory's budget or use a coarser --grid-step");
  }
  catch (const std::exception & e)
  {
    return Fail(1, e.what());
  }
}
