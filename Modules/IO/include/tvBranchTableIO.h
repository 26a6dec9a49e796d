/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvBranchTableIO_h
#define tvBranchTableIO_h

#include "itkCenterlineGraphMeasurements.h"

#include <string>
#include <vector>

namespace tubevote
{
/** branches.csv: one header line, then one row per BranchMeasurement, in the
 * given order (MeasureBranches() gives GetBranches() order). Columns:
 *   id, component, label, start_vertex, end_vertex, start_type, end_type
 *   (endpoint | junction | cycle), length_mm, chord_mm, tortuosity,
 *   mean_radius_mm, min_radius_mm, max_radius_mm, start_radius_mm,
 *   end_radius_mm, mean_curvature_per_mm, max_curvature_per_mm,
 *   direction_x, direction_y, direction_z (unit chord, start -> end),
 *   angle_deg (to the reference axis, in [0, 90]), vertices, closed (0 | 1).
 * Numbers are written in the shortest form that reads back to the same double
 * (std::to_chars), undefined values (tortuosity and angle of a closed
 * branch) as "nan"; comma separated, '\n' line ends, no locale: the same rows
 * give byte-identical files. Throws InputError when the file cannot be
 * written. */
void
WriteBranchTableCSV(const std::vector<itk::BranchMeasurement> & rows, const std::string & path);

/** components.csv: one row per ComponentSummary. Columns:
 *   id, label, vertices, edges, branches, junctions, endpoints, cycles,
 *   length_mm, bbox_min_x, bbox_min_y, bbox_min_z, bbox_max_x, bbox_max_y,
 *   bbox_max_z, volume_mm3.
 * Same number format as WriteBranchTableCSV(). */
void
WriteComponentTableCSV(const std::vector<itk::ComponentSummary> & rows, const std::string & path);

/** Read the files above back (header checked). Throws InputError on a
 * missing file, a different header, a row with the wrong number of fields or
 * an unreadable value. */
std::vector<itk::BranchMeasurement>
ReadBranchTableCSV(const std::string & path);
std::vector<itk::ComponentSummary>
ReadComponentTableCSV(const std::string & path);

/** The header lines (without '\n'), for documentation and tests. */
std::string
BranchTableHeader();
std::string
ComponentTableHeader();
} // namespace tubevote

#endif
