/*=========================================================================
 *  TubeVote command line: many labels per input.
 *=========================================================================*/
#ifndef tvLabels_h
#define tvLabels_h

#include "itkCenterlineGraph.h"
#include "itkImage.h"
#include "itkVector.h"
#include "tvCenterlineCommand.h"

#include <string>
#include <vector>

namespace tubevote
{
/** "X,Y,Z" (also space or semicolon separated) -> a non-zero finite vector;
 * also "x", "y", "z". Throws UsageError otherwise. */
itk::Vector<double, 3>
ParseReferenceAxis(const std::string & text);

/** `tubevote centerline MAP --label all`: one full run per non-zero label
 * (its own boundary points, r_max, vote, graph and clean-up, so nothing is
 * shared or bridged across labels), each in <output>/label-<L>/; then the
 * merged graph (vertex Label = L) in <output>/: centerline.json/.vtp/.mrk.json
 * /.swc, branches.csv, components.csv, merged from the runs' graphs in
 * memory. Returns 0. */
int
RunCenterlineAllLabels(const CenterlineOptions & options);
} // namespace tubevote

#endif
