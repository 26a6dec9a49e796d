/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvSurfaceSampler_h
#define tvSurfaceSampler_h

#include "itkOrientedPointSet.h"
#include "tvTubeTree.h"

#include <cstdint>
#include <vector>

namespace tubevote
{
namespace testing
{
/** Options of SampleSurface / SampleOrientedPoints. Lengths in mm. */
struct SamplingOptions
{
  /** Target distance between neighbouring samples (mm), along the axis and
   * around each ring. Default 0.5 mm. Must be > 0. */
  double Spacing{ 0.5 };

  /** Keep only the half a single scanner sees: the samples whose OUTWARD
   * normal n_out satisfies n_out . ViewDirection > 0. Default off. */
  bool OneSided{ false };
  /** Direction from the object towards the scanner (need not be unit).
   * Default +y, which sees every default phantom from the side. */
  Vector3 ViewDirection{ TubeTree::MakeVector(0.0, 1.0, 0.0) };

  /** Holes: NumberOfHoles discs of HoleRadius (mm, Euclidean) around
   * centres drawn uniformly among the samples left after the one-sided cut.
   * Default none, radius 2 mm. */
  std::size_t NumberOfHoles{ 0 };
  double      HoleRadius{ 2.0 };

  /** Gaussian noise: isotropic on positions (sigma per coordinate, mm) and
   * on normals (tangential perturbation of sigma radians, then
   * renormalised). Default none. */
  double PositionNoiseSigma{ 0.0 };
  double NormalNoiseSigma{ 0.0 };

  /** Seed of the std::mt19937 that draws holes and noise. Default 0. */
  std::uint32_t Seed{ 0 };

  /** Close free ends with the hemispheres of the end balls. Default off:
   * open ends, as a scan of a tube that continues outside the field. */
  bool Caps{ false };
  /** Add the spherical patches of the balls at nodes where branches meet
   * (the part of the union surface no branch's lateral surface covers, e.g.
   * the outside of a bifurcation). Default on. */
  bool FillJunctions{ true };
};

/** One surface sample: position (mm), unit normal pointing INTO the object,
 * and the branch it was sampled on (TubeTree::NoBranch for a node sphere). */
struct SurfaceSample
{
  Point3      Position{ 0.0 };
  Vector3     InwardNormal{ 0.0 };
  std::size_t Branch{ TubeTree::NoBranch };
};

/** \brief Oriented samples of the canal surface of a TubeTree.
 *
 * Each branch is sampled on rings Spacing apart along its arc length, with
 * points Spacing apart around each ring (alternate rings offset by half a
 * step). Points sit on the envelope of the balls, so on a cone the normal is
 * the true cone-surface normal, tilted from the radial direction by atan(dr/ds).
 * Union semantics: a branch's samples that lie strictly inside another
 * branch's tube are dropped (a branch is assumed not to overlap itself,
 * which holds for every TubeTree builder); node spheres keep only their
 * uncovered part. Then, in this order: one-sided cut, holes, position noise,
 * normal noise. Deterministic for a given seed.
 *
 * Throws std::invalid_argument on an empty tree, Spacing <= 0, a zero view
 * direction when OneSided, or a negative noise sigma or hole radius.
 */
std::vector<SurfaceSample>
SampleSurface(const TubeTree & tree, const SamplingOptions & options = SamplingOptions());

/** The same samples as an itk::OrientedPointSet3 (float points, inward unit
 * normals as point data), ids 0..N-1 in SampleSurface order. */
itk::OrientedPointSet3::Pointer
SampleOrientedPoints(const TubeTree & tree, const SamplingOptions & options = SamplingOptions());

} // namespace testing
} // namespace tubevote

#endif
