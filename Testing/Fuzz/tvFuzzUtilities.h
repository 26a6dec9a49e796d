/*=========================================================================
 *  Shared helpers of the libFuzzer targets.
 *=========================================================================*/
#ifndef tvFuzzUtilities_h
#define tvFuzzUtilities_h

#include "tvMeshIO.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace tvfuzz
{
/** Writes the input to a per-process temporary file with the extension. */
inline std::string
WriteInput(const uint8_t * data, size_t size, const char * extension)
{
  const std::string path = "/tmp/tvfuzz-" + std::to_string(::getpid()) + extension;
  FILE *            f = std::fopen(path.c_str(), "wb");
  if (f)
  {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

/** A mesh the reader returns must be usable: finite points, valid cells. */
inline void
CheckMesh(const tubevote::TriangleMeshType * mesh)
{
  const auto n = mesh->GetNumberOfPoints();
  for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (!std::isfinite(it.Value()[k]))
      {
        std::abort();
      }
    }
  }
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    for (auto p = cell->PointIdsBegin(); p != cell->PointIdsEnd(); ++p)
    {
      if (*p >= n)
      {
        std::abort();
      }
    }
  }
}
} // namespace tvfuzz

#endif
