/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvWoodKnots_h
#define tvWoodKnots_h

#include "tvTubeTree.h"

#include <vector>

namespace tubevote
{
namespace testing
{
/** The truth of one knot: a straight cone from the pith (the z axis) out.
 * Angles in degrees, lengths in mm. */
struct WoodKnot
{
  Point3  Start{ 0.0 };          ///< on the pith, (0, 0, PithHeight)
  Point3  End{ 0.0 };            ///< outer end of the axis, Start + Length * Direction
  Vector3 Direction{ 0.0 };      ///< unit, outwards (positive z component when the angle < 90)
  double  PithHeight{ 0.0 };     ///< z of Start
  double  InsertionAngle{ 0.0 }; ///< between the knot axis and the pith axis (+z), in (0, 90]
  double  Azimuth{ 0.0 };        ///< of the knot axis about z, from +x towards +y, in [0, 360)
  double  Length{ 0.0 };         ///< axis length, pith to outer end
  double  PithRadius{ 0.0 };     ///< radius at the pith (small, > 0)
  double  BaseRadius{ 0.0 };     ///< radius at the outer end
  /** The truth radius at arc length s from the pith (clamped to [0, Length]). */
  double
  RadiusAt(double s) const;
  /** Arc length of the projection of p on the knot axis (not clamped). */
  double
  AxisCoordinate(const Point3 & p) const;
};

/** Parameters of MakeWoodKnots. The knots follow a fixed, deterministic
 * pattern (no random numbers): knot k (0-based) sits at PithHeight
 * FirstHeight + k * HeightStep, azimuth k * AzimuthStep (golden angle by
 * default), and takes its insertion angle, length and base radius from
 * permutations of evenly spaced values in [MinimumAngle, MaximumAngle],
 * [MinimumLength, MaximumLength], [MinimumBaseRadius, MaximumBaseRadius]; the
 * base radius is capped at MaximumBaseRadiusRatio * length (a knot is a tube,
 * not a stub). */
struct WoodKnotsParameters
{
  unsigned int NumberOfKnots{ 12 };
  double       LogRadius{ 150.0 }; ///< the log; every knot ends inside it
  double       FirstHeight{ 0.0 };
  double       HeightStep{ 16.0 };
  double       AzimuthStep{ 137.50776405003785 };
  double       MinimumAngle{ 50.0 };
  double       MaximumAngle{ 80.0 };
  double       MinimumLength{ 40.0 };
  double       MaximumLength{ 120.0 };
  double       MinimumBaseRadius{ 5.0 };
  double       MaximumBaseRadius{ 15.0 };
  double       MaximumBaseRadiusRatio{ 0.25 };
  double       PithRadius{ 1.0 };
  /** Smallest gap (mm) between the surfaces of two knots. */
  double MinimumClearance{ 6.0 };
};

/** A wood log's knots as a TubeTree: one straight two-point branch per knot
 * (radius PithRadius at the pith, BaseRadius at the outer end, union-of-balls
 * semantics, so the outer end is a rounded cap of radius BaseRadius), in knot
 * order, and the per-knot truth in `knots`. Only the knots are modelled, not
 * the wood. Throws std::invalid_argument on bad parameters, a knot that leaves
 * the log, or two knots closer than MinimumClearance. */
TubeTree
MakeWoodKnots(const WoodKnotsParameters & parameters, std::vector<WoodKnot> & knots);
} // namespace testing
} // namespace tubevote

#endif
