/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMeshIO_h
#define tvMeshIO_h

#include "itkMesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace tubevote
{
/** The triangle mesh every TubeVote mesh reader returns: float coordinates,
 * every cell an itk::TriangleCell, physical units of the file (mm assumed). */
using TriangleMeshType = itk::Mesh<float, 3>;

/** What ReadTriangleMesh() met in the file.
 * - numberOfPoints: vertices read (unused vertices are kept);
 * - numberOfInputFaces: polygons in the file;
 * - numberOfTriangles: triangles in the returned mesh;
 * - numberOfDegenerateFaces: input faces dropped because they have fewer
 *   than 3 vertices or every triangle of their fan has zero area (repeated
 *   or collinear vertices). Zero-area fan triangles of an otherwise valid
 *   polygon are dropped silently;
 * - numberOfNonTriangleFacesTriangulated: polygons with more than 3
 *   vertices, split into a triangle fan;
 * - format: "OFF", "PLY", "STL (ASCII)", "STL (binary)", "OBJ",
 *   "VTK legacy" or "VTP". */
struct MeshReadReport
{
  std::size_t numberOfPoints{ 0 };
  std::size_t numberOfInputFaces{ 0 };
  std::size_t numberOfTriangles{ 0 };
  std::size_t numberOfDegenerateFaces{ 0 };
  std::size_t numberOfNonTriangleFacesTriangulated{ 0 };
  std::string format;
};

/** Reads a surface mesh and returns it as triangles.
 * - path: .off (ITK OFFMeshIO), .ply (ASCII or binary), .stl (ASCII or
 *   binary, also binary files whose header starts with "solid"), .obj,
 *   .vtk (legacy polydata) or .vtp; the extension is case-insensitive;
 * - report: optional, filled with the counts above.
 *
 * Throws tubevote::InputError (one line naming the file) when the file is
 * missing, empty, truncated or unparsable, has a wrong magic, has NaN/Inf
 * coordinates, a face index out of range, no faces, or only degenerate
 * faces. VTK diagnostics never reach stderr. */
TriangleMeshType::Pointer
ReadTriangleMesh(const std::string & path, MeshReadReport * report = nullptr);

/** Builds the triangle mesh from plain arrays, with the same checks and
 * counts as ReadTriangleMesh() (used by the readers; handy in tests).
 * - points: #V x 3 coordinates;
 * - faces: polygons as vertex-id lists (any size; fan-triangulated);
 * - path: the file name used in error messages. */
TriangleMeshType::Pointer
BuildTriangleMesh(const std::vector<double> &                      points,
                  const std::vector<std::vector<long long>> & faces,
                  const std::string &                              path,
                  MeshReadReport *                                 report = nullptr);

} // namespace tubevote

#endif
