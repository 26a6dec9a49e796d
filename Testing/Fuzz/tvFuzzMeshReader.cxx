/*=========================================================================
 *  libFuzzer target: the mesh readers (OFF, PLY, STL, OBJ, VTK, VTP).
 *  The first byte picks the format; the rest is the file. Any input must
 *  either read or throw tubevote::InputError: no crash, no hang, no other
 *  exception.
 *=========================================================================*/
#include "tvFuzzUtilities.h"
#include "tvInputError.h"
#include "tvMeshIO.h"

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 1)
  {
    return 0;
  }
  static const char * extensions[] = { ".off", ".ply", ".stl", ".obj", ".vtk", ".vtp" };
  const std::string   path = tvfuzz::WriteInput(data + 1, size - 1, extensions[data[0] % 6]);
  try
  {
    tubevote::MeshReadReport report;
    auto                     mesh = tubevote::ReadTriangleMesh(path, &report);
    tvfuzz::CheckMesh(mesh.GetPointer());
  }
  catch (const tubevote::InputError &)
  {
  }
  return 0;
}
