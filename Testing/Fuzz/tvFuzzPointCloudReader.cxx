/*=========================================================================
 *  libFuzzer target: the point-cloud readers (PLY vertices, text x y z
 *  [nx ny nz]). The first byte picks the format.
 *=========================================================================*/
#include "tvFuzzUtilities.h"
#include "tvInputError.h"
#include "tvPointCloudIO.h"

#include <cmath>
#include <cstdlib>

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 1)
  {
    return 0;
  }
  static const char * extensions[] = { ".ply", ".xyz", ".pts", ".txt" };
  const std::string   path = tvfuzz::WriteInput(data + 1, size - 1, extensions[data[0] % 4]);
  try
  {
    tubevote::PointCloudReadReport report;
    auto                           cloud = tubevote::ReadPointCloud(path, &report);
    for (auto it = cloud->GetPoints()->Begin(); it != cloud->GetPoints()->End(); ++it)
    {
      for (int k = 0; k < 3; ++k)
      {
        if (!std::isfinite(it.Value()[k]))
        {
          std::abort(); // the reader promised finite coordinates
        }
      }
    }
  }
  catch (const tubevote::InputError &)
  {
  }
  return 0;
}
