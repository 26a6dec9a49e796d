/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvReportPage_h
#define tvReportPage_h

#include "tvDisplaySurface.h"
#include "tvRunFolder.h"

#include <nlohmann/json.hpp>

#include <string>

namespace tubevote
{
/** \brief The HTML report of one run: a self-contained page (no server,
 * no network) with a 3-D view of the surface and the centerline as tubes
 * coloured by radius, the branch and component tables, plots and the
 * run's record.
 *
 * MakeReportData() gathers what the page shows as one JSON object (the
 * graph's vertices, branches and tables, the run's parameters, record,
 * extraction counts and timings, the display surface as base64 float32 /
 * uint32 arrays, and a note when the surface is missing). WriteReportPage()
 * writes the page: the data in a <script type="application/json">, and
 * three.js (TUBEVOTE_THREE_VERSION, MIT licence, inlined at build time from
 * the npm registry) with the page's own script and style. The page marks
 * its state for tests in `#tv-status` (data-state="ready" once drawn).
 * \sa ReadRunFolder, MakeDisplaySurface, Documentation/Report.md
 * \ingroup TubeVoteReport */
nlohmann::json
MakeReportData(const RunFolder & run, const DisplaySurface * surface, const std::string & surfaceNote);

/** Writes the page of \a data (MakeReportData()) to \a path. Throws
 * InputError when the file cannot be written. */
void
WriteReportPage(const nlohmann::json & data, const std::string & path);

/** The version of the inlined three.js, e.g. "0.170.0". */
const char *
ReportRendererVersion();
} // namespace tubevote

#endif
