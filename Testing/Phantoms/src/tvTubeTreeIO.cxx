/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvTubeTreeIO.h"

#include <iomanip>
#include <ostream>

namespace tubevote
{
namespace testing
{
void
WriteTubeTreeJSON(std::ostream & os, const TubeTree & tree, const std::string & shape)
{
  const auto precision = os.precision(12);
  os << "{\"shape\": \"" << shape << "\", \"junctions\": " << tree.GetExpectedNumberOfJunctions()
     << ", \"endpoints\": " << tree.GetExpectedNumberOfEndpoints()
     << ", \"components\": " << tree.GetExpectedTopology().Components << ", \"branches\": [";
  for (std::size_t b = 0; b < tree.GetBranches().size(); ++b)
  {
    const auto & br = tree.GetBranches()[b];
    os << (b ? ", " : "") << "{\"closed\": " << (br.Closed ? "true" : "false") << ", \"points\": [";
    for (std::size_t i = 0; i < br.Points.size(); ++i)
    {
      os << (i ? ", " : "") << "[" << br.Points[i][0] << ", " << br.Points[i][1] << ", " << br.Points[i][2] << ", "
         << br.Radii[i] << "]";
    }
    os << "]}";
  }
  os << "]}\n";
  os.precision(precision);
}
} // namespace testing
} // namespace tubevote
