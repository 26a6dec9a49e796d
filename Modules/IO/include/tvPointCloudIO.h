/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPointCloudIO_h
#define tvPointCloudIO_h

#include "itkOrientedPointSet.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace tubevote
{
/** What ReadPointCloud() met in the file.
 * - numberOfPoints: points read;
 * - hasNormals: true when the file gives a normal per point (PLY nx ny nz,
 *   or 6 values per text line); when false every normal is (0, 0, 0);
 * - format: "PLY" or "text". */
struct PointCloudReadReport
{
  std::size_t numberOfPoints{ 0 };
  bool        hasNormals{ false };
  std::string format;
};

/** Reads an (optionally oriented) point cloud.
 * - path: .ply with vertex properties x y z [nx ny nz] and no faces, or a
 *   text file .xyz/.txt/.pts/.asc with "x y z [nx ny nz]" per line
 *   (spaces, tabs or commas; '#' starts a comment; a first line holding only
 *   the point count, as some .pts files have, is checked and skipped);
 * - report: optional; pass one to learn whether normals were present.
 *
 * Returns an itk::OrientedPointSet3: point i = coordinates, point data i =
 * the file's normal scaled to unit length, or (0,0,0) when the file has
 * none. Normals are kept in the file's orientation convention (usually
 * outward); turning them inward is the job of the Sources module.
 *
 * Throws tubevote::InputError (one line naming the file) when the file is
 * missing, empty, truncated or unparsable, has NaN/Inf values, a zero-length
 * normal, no points, or is a PLY with faces (read it as a mesh). */
itk::OrientedPointSet3::Pointer
ReadPointCloud(const std::string & path, PointCloudReadReport * report = nullptr);

/** Builds the point cloud from plain arrays, with the same checks as
 * ReadPointCloud() (used by it; the Python binding's arrays).
 * - points: the coordinates, mm; normals: one per point, or none (any
 *   length: normalised; zero or non-finite throws);
 * - path: the name used in error messages. */
itk::OrientedPointSet3::Pointer
BuildPointCloud(const std::vector<std::array<double, 3>> & points,
                const std::vector<std::array<double, 3>> & normals, const std::string & path);

/** True for text point clouds (.xyz .txt .pts .asc) and for PLY files whose
 * header declares no faces; false for other files (meshes). Throws
 * InputError when the file is missing or is a PLY without a valid header. */
bool
IsPointCloudFile(const std::string & path);

} // namespace tubevote

#endif
