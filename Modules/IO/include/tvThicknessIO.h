/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvThicknessIO_h
#define tvThicknessIO_h

#include "itkOrientedPointSet.h"
#include "tvMeshIO.h"

#include <string>
#include <vector>

namespace tubevote
{
/** Writes the surface coloured by local thickness (paper, Sec. IV-A) as VTK
 * XML polydata.
 * - mesh: triangle mesh (#F triangles, as read by ReadTriangleMesh());
 * - perFaceThickness: #F values, one per triangle in cell-id order (NaN
 *   where a face's ray found no maximum), written as cell data "Thickness";
 * - path: output .vtp file;
 * - runId: when not empty, the field data "TubeVoteRunId" (tvRunRecord.h).
 * Throws std::invalid_argument if the sizes differ or a cell is not a
 * triangle, InputError if the file cannot be written. */
void
WriteThicknessVTP(const TriangleMeshType & mesh, const std::vector<float> & perFaceThickness,
                  const std::string & path, const std::string & runId = std::string());

/** Point-cloud variant: one vertex cell per point, point data "Thickness"
 * (#P values) and "Normals" (the point set's normals).
 * - points: #P oriented points; perPointThickness: #P values; path: .vtp. */
void
WriteThicknessVTP(const itk::OrientedPointSet3 & points, const std::vector<float> & perPointThickness,
                  const std::string & path, const std::string & runId = std::string());

} // namespace tubevote

#endif
