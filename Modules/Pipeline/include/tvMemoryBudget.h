/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMemoryBudget_h
#define tvMemoryBudget_h

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkImageBase.h"
#include "itkOrientedPointSet.h"

#include <cstddef>

namespace tubevote
{
/** \brief The memory model of a run (issue 6): what the vote, the maps and
 * the graph will need, checked against a budget before the vote.
 *
 * RunPipeline calls CheckMemoryBudget() once the grid is known. The
 * functions are free so that a front end can also ask for the default
 * budget or an estimate on its own.
 *
 * \sa RunPipeline
 * \ingroup TubeVotePipeline
 */

/** The largest virtual size of one map, bytes: 1 TiB, 2^38 voxels of 4 B.
 * The maps are lazily mapped, so the budget is checked against what the
 * rays will touch (TouchedMapBytes); this caps the address space the four
 * maps take and the estimate's page bitmap (1/32768 of it). */
constexpr double MaximumMapBytes = 1099511627776.0;

/** Default memory budget: 3/4 of the physical memory, bytes (8 GiB when the
 * system does not say). */
double
DefaultMemoryBudget();

/** Resident memory of this process now and its peak so far, bytes (Linux
 * /proc/self/status VmRSS and VmHWM; 0 where unavailable). Image buffers
 * released to itk::LazyZeroImageContainer's cache count as free. */
void
ResidentBytes(double & current, double & peak);

/** Voxels of the graph's dilation ball, as ConfidenceToCenterlineGraphFilter
 * paints them (GetDilationOffsets) for `distance` mm on a grid of `spacing`
 * mm; for a ball over 64 voxels in radius along an axis, its volume in
 * voxels instead of a count over 129^3 offsets or more. */
double
BallVoxels(const double spacing[3], double distance);

/** Bytes of the four full-grid maps that the vote will make resident, as
 * the rays will touch them: the accumulation (uint32) on every page a ray
 * crosses (DigitalRayTraversal from each point along its normal for
 * `accumulationDistance` mm, both ways when `bidirectional`; 2 MiB pages
 * when NormalAccumulationImageFilter maps huge pages (its MapsHugePages),
 * else 4 KiB), and the votes, confidence and radius (4 B, 4 KiB pages) on
 * the pages that hold a ray's maximum, found as
 * AccumulationConfidenceImageFilter finds them (each ray's first strict
 * maximum of the accumulation). `grid` is the accumulation grid (geometry
 * only, never allocated). Exact for all four: the maxima come from two more
 * walks of the rays over a count table of the touched pages only (the
 * accumulation's own small-page bytes, no more than the accumulation will
 * take, freed before the return). With `bidirectional` (the orientation
 * vote, which makes no other map) the accumulation only. A sparse input on
 * a fine grid costs the pages its rays cross, a dense one up to the whole
 * grid. Parallel; the count does not depend on the split. */
double
TouchedMapBytes(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid, double accumulationDistance,
                bool bidirectional);

/** The maps' bytes before a one-way vote, from one walk of the rays (a
 * third of TouchedMapBytes's three): the accumulation's exactly, as
 * TouchedMapBytes counts them, and a bound of the votes, confidence and
 * radius maps' (3 x 4 KiB per touched accumulation page or per point,
 * whichever is fewer: a ray's maximum lies on a page it crosses). Once the
 * vote has run, RayMaximaMapBytes gives the latter exactly, and their sum is
 * TouchedMapBytes's figure. */
struct TouchedMapBound
{
  double accumulationBytes{ 0.0 };
  double maximaBytesBound{ 0.0 };

  double
  Bytes() const
  {
    return accumulationBytes + maximaBytesBound;
  }
};

TouchedMapBound
BoundTouchedMapBytes(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid, double accumulationDistance);

/** Bytes of the votes, confidence and radius maps that a vote on `grid`
 * wrote: 3 x 4 KiB per page holding a ray maximum (Offset >= 0). */
double
RayMaximaMapBytes(const itk::RayMaximum * maxima, std::size_t count, const itk::ImageBase<3> & grid);

/** CheckMemoryBudget's estimate in the two parts that the maps' bytes
 * enter: Bytes(mapBytes) = max(peak so far, rest + mapBytes), with the
 * resident size and peak as they were when EstimatePeak was called. */
class PeakEstimate
{
public:
  double
  Bytes(double mapBytes) const
  {
    return mapBytes + m_Rest > m_PeakSoFar ? mapBytes + m_Rest : m_PeakSoFar;
  }

  /** Bytes(mapBytes), or UsageError naming the bytes needed and the budget. */
  double
  Check(double mapBytes, double budget) const;

private:
  friend PeakEstimate
  EstimatePeak(const double grid[3], const double crop[3], double ballVoxels, double rmax, std::size_t numberOfPoints,
               double extraBytes, double step);
  double m_PeakSoFar{ 0.0 };
  double m_Rest{ 0.0 };
  double m_Grid[3]{ 0.0, 0.0, 0.0 };
  double m_Step{ 0.0 };
};

/** The estimate of CheckMemoryBudget (the same arguments) without the
 * check and without the maps, for a check whose maps' bytes come later. */
PeakEstimate
EstimatePeak(const double grid[3], const double crop[3], double ballVoxels, double rmax, std::size_t numberOfPoints,
             double extraBytes, double step);

/** Peak-memory estimate of the rest of the run, checked against the budget
 * before the vote. What is still to come:
 * - the four maps of the full grid (accumulation, votes, confidence, radius:
 *   4 B each), alive until the end: `mapBytes` when >= 0 (TouchedMapBytes,
 *   what the rays will make resident of these lazily mapped maps), else
 *   counted in full, 16 B per grid voxel;
 * - the graph's lists over its dilated set (offsets, components, centre
 *   flags, the fast marching's neighbours, times, labels and heap, levels and
 *   regions): about 64 B per voxel of the set. No image of the crop is
 *   allocated (SparseFaceComponents, SparseFastMarching). The set is the
 *   balls of the dilation around the centerline voxels, which line the
 *   axes: a tube of radius r has about 2 pi r / h surface points per grid
 *   step of its axis, so with r = r_max / 2 and an axis 4 voxels thick
 *   there are about 4 h points / (pi r_max) centerline voxels; at most one
 *   per point (each ray has one maximum), and the set at most the crop (the
 *   centerline box plus the dilation);
 * - per point: two copies of its ray maximum (16 B each), its thickness and
 *   the thickness model: ~96 B;
 * - extraBytes: what the caller adds at the peak (the command line: one map
 *   pasted into the full input grid at a time, for the maps asked for in
 *   formats other than NRRD).
 * `grid` and `crop` are voxel counts per axis, `step` the grid step (mm).
 * Added to the resident size now; the peak so far is a lower bound. Throws
 * UsageError naming the bytes needed and the budget. Returns the estimate. */
double
CheckMemoryBudget(const double grid[3], const double crop[3], double ballVoxels, double rmax,
                  std::size_t numberOfPoints, double extraBytes, double budget, double step, double mapBytes = -1.0);
} // namespace tubevote

#endif
