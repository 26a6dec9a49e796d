/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvTubeTreeIO_h
#define tvTubeTreeIO_h

#include "tvTubeTree.h"

#include <iosfwd>
#include <string>

namespace tubevote
{
namespace testing
{
/** \brief Writes the truth of a phantom as JSON (the PREFIX.truth.json of
 * tvMakePhantom and tvTreeBench), 12 significant digits, one line:
 *
 *   {"shape": S, "junctions": J, "endpoints": E, "components": C,
 *    "branches": [{"closed": false, "points": [[x, y, z, r], ...]}, ...]}
 *
 * J, E and C are the tree's expected topology; coordinates and radii in mm.
 * A reader needs only "branches" to rebuild the tree with AddBranch (branch
 * order and vertex order are kept). The shape name is written as given (no
 * escaping: use a plain identifier).
 */
void
WriteTubeTreeJSON(std::ostream & os, const TubeTree & tree, const std::string & shape);
} // namespace testing
} // namespace tubevote

#endif
