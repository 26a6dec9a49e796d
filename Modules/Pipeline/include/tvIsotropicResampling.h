/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvIsotropicResampling_h
#define tvIsotropicResampling_h

#include "tvPipeline.h"

#include <string>

namespace tubevote
{
/** \brief An anisotropic volume onto an isotropic grid at its finest
 * spacing, before the vote.
 *
 * On a 0.5 x 0.5 x 0.7 mm grid every spacing-derived length of the graph
 * steps (dilation, cross-section slab, junction and spur limits) follows
 * the coarsest spacing, and the boundary points and the confident voxels
 * are 0.7 mm apart along one axis: on Murray trees the thin-branch recall
 * fell from 0.95 to 0.81 and F1 from 0.98 to 0.90 (Validation.md). The
 * foreground indicator (1 inside under the rule, 0 outside) interpolated
 * linearly and cut at 0.5 (ties inside) places the boundary between the slices where the
 * segmentation's own voxels put it, and the same tree then comes out as on
 * an isotropic mask (F1 0.97), as vmtkimageresampling or
 * ResampleScalarVolume are used before VMTK's centerlines.
 *
 * The isotropic grid keeps the input grid's origin, direction and extent
 * (the last voxel may fall up to one new voxel short of the old one); the
 * maps of the run lie on it (VoteGrid). */

/** True when the largest spacing of `grid` exceeds the smallest by more
 * than 1 %: such a grid is resampled unless PipelineParameters::nativeGrid. */
bool
IsAnisotropic(const itk::ImageBase<3> & grid);

/** The grid a volume input votes on, and that its maps lie on: the input's
 * own grid, or its isotropic counterpart (never allocated) when it is
 * anisotropic and `parameters.nativeGrid` is off. Meshes and clouds:
 * nullptr (their maps lie on their own accumulation grid). */
VolumeImageType::Pointer
VoteGrid(const PipelineInput & input, const PipelineParameters & parameters);

/** A volume input on `grid` (VoteGrid's): the foreground indicator of
 * `input.volume` under `rule`, resampled with itk::ResampleImageFilter and
 * linear interpolation over the foreground box plus one voxel, as float in
 * [0, 1]. Its foreground is "value >= 0.5" (ResampledVolumeParameters). Throws UsageError, before allocating, when the resampled
 * box (4 bytes a voxel) and its indicator (1 byte) exceed `budgetBytes`. */
PipelineInput
ResampleVolumeInput(const PipelineInput & input, const ForegroundRule & rule, const VolumeImageType & grid,
                    double budgetBytes);

/** `parameters` with the foreground rule of a ResampleVolumeInput volume
 * (value >= 0.5: a threshold just below 0.5, inside above, no label): what the volume steps read it
 * with. The label tag of the graph still comes from the caller's. */
PipelineParameters
ResampledVolumeParameters(const PipelineParameters & parameters);
} // namespace tubevote

#endif
