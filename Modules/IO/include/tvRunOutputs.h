/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvRunOutputs_h
#define tvRunOutputs_h

#include "tvCenterlineGraphIO.h"
#include "tvPipeline.h"

#include <string>
#include <vector>

namespace tubevote
{
/** The "parameters" and "extraction" sections of centerline.json for a run
 * of RunPipeline: the parameters in use (resolved defaults from the
 * summary), the options as the command line spells them (with a volume's
 * "label", "threshold" and "inside" when set), and the counts.
 * - run, parameters: the result and the parameters of the run;
 * - inputName: the "input" entry (the CLI: the input file's name). */
GraphFileMetadata
MakeRunMetadata(const PipelineResult & run, const PipelineParameters & parameters, const std::string & inputName);

/** Where WriteRunFiles() writes each file (paths of temporary names, e.g.
 * from an OutputTransaction). The graph's VTP and markups may be written
 * to several paths (the CLI's --output-model, --output-curve). */
struct RunOutputPaths
{
  std::string              thickness;  ///< thickness.vtp
  std::vector<std::string> graphVTP;   ///< centerline.vtp, ...
  std::string              json;       ///< centerline.json
  std::vector<std::string> markups;    ///< centerline.mrk.json (LPS), ...
  std::string              swc;        ///< centerline.swc
  std::string              branches;   ///< branches.csv
  std::string              components; ///< components.csv
};

/** \brief The files of `tubevote centerline`'s output folder except the
 * maps: thickness.vtp and the graph's VTP files on a thread of their own
 * (all VTK calls on that one thread), the text files meanwhile on the
 * calling one. `input` is the run's input (its mesh colours thickness.vtp;
 * other inputs: the run's points). Throws InputError when a file cannot be
 * written. The CLI and the Python binding call it. */
void
WriteRunFiles(const PipelineInput & input, const PipelineResult & run, const GraphFileMetadata & metadata,
              const RunOutputPaths & paths);

/** The three maps of a run on `grid` (WriteMapOnGrid, tvMapOnGridWriter.h:
 * gzip NRRD for .nrrd paths, any other format ITK writes otherwise): a
 * volume's input grid (the maps are on its foreground box) or, for meshes
 * and clouds, nullptr (each map's own grid). Empty paths are skipped.
 * `runId`: the NRRD key "tubevote_run_id" when not empty (tvRunRecord.h). */
void
WriteRunMaps(const PipelineMaps & maps, const itk::ImageBase<3> * grid, const std::string & accumulationPath,
             const std::string & confidencePath, const std::string & radiusPath,
             const std::string & runId = std::string());
} // namespace tubevote

#endif
