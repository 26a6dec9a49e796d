/*=========================================================================
 *  TubeVote command line: `tubevote report`.
 *
 *  tubevote report RUN_FOLDER [-o report.html] [--max-triangles N]
 *=========================================================================*/
#ifndef tvReportCommand_h
#define tvReportCommand_h

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>

namespace tubevote
{
struct ReportCommandOptions
{
  std::string folder;
  std::string output;                ///< default: <folder>/report.html
  std::size_t maximumTriangles{ 40000 };
  bool        quiet{ false };
};

/** Declares `report` on \a app and returns it. */
CLI::App *
AddReportCommand(CLI::App & app, ReportCommandOptions & options);

/** Runs it (exceptions as RunCenterline: UsageError / InputError -> 2). */
int
RunReport(const ReportCommandOptions & options);

/** The report of a run, written to \a path as it is (the caller renames
 * it into place): reads the run's centerline.json at \a jsonPath (its
 * folder: \a folder), the run's input surface (ReadSurfaceForRender; for a
 * volume its boundary surface), decimated to \a maximumTriangles, and
 * writes the page (tvReportPage.h). A missing input leaves the surface
 * out, with a note on the page. Returns the page's size in bytes. Used by
 * `report` and by `centerline --report`, which writes the page into the
 * run's staging folder with the other files. */
std::size_t
WriteRunReport(const std::string & folder, const std::string & jsonPath, const std::string & path,
               std::size_t maximumTriangles);
} // namespace tubevote

#endif
