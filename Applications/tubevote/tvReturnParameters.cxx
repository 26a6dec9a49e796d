/*=========================================================================
 *  TubeVote command line: the 3D Slicer return-parameter file.
 *=========================================================================*/
#include "tvReturnParameters.h"

#include <charconv>
#include <fstream>
#include <string>

namespace tubevote
{
namespace
{
/** Shortest round-trip form, independent of the locale (Slicer parses the
 * value with the "C" conventions). */
std::string
FormatDouble(double value)
{
  char       buffer[64]; // a double takes at most 24
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}
} // namespace

bool
WriteReturnParameterFile(const std::string & path, const ReturnParameters & values)
{
  std::ofstream ret(path);
  ret << "vertexCount = " << values.vertexCount << "\n";
  ret << "branchCount = " << values.branchCount << "\n";
  ret << "totalLength = " << FormatDouble(values.totalLength) << "\n";
  ret << "rmaxUsed = " << FormatDouble(values.rmaxUsed) << "\n";
  ret.close();
  return !ret.fail();
}
} // namespace tubevote
