/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPipelineInputKind_h
#define tvPipelineInputKind_h

namespace tubevote
{
/** What RunPipeline runs on: a triangle mesh, a point cloud (with or
 * without normals) or a segmented volume.
 * \ingroup TubeVotePipeline */
enum class PipelineInputKind
{
  Mesh,
  PointCloud,
  Volume
};
} // namespace tubevote

#endif
