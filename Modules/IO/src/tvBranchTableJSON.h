/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvBranchTableJSON_h
#define tvBranchTableJSON_h

// Private helper of TubeVoteIO (not installed): the JSON form of the branch
// and component tables, shared by centerline.json.

#include "itkCenterlineGraphMeasurements.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace tubevote
{
namespace detail
{
using OrderedJson = nlohmann::ordered_json;

/** "branchMeasurements": one object per row, keys in a fixed order. */
OrderedJson
BranchMeasurementsToJSON(const std::vector<itk::BranchMeasurement> & rows);

/** "components": one object per row. */
OrderedJson
ComponentSummariesToJSON(const std::vector<itk::ComponentSummary> & rows);
} // namespace detail
} // namespace tubevote

#endif
