/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMurrayTree_h
#define tvMurrayTree_h

#include "tvTubeTree.h"

#include <cstddef>
#include <cstdint>

namespace tubevote
{
namespace testing
{
/** Parameters of MakeMurrayTree. Lengths in mm, angles in degrees. The
 * defaults make the issue-19 tree: root radius 8 voxels and tips of about 1
 * voxel at 0.5 mm voxels, up to 300 branches. */
struct MurrayTreeParameters
{
  std::uint32_t Seed{ 1 };           ///< RandomSource seed; the same seed gives the same tree everywhere
  double        RootRadius{ 4.0 };   ///< radius at the start of the root branch
  /** A branch is split only if both daughters can start at >= this (a
   * symmetric split: end radius >= 2^(1/3) x this); the drawn ratio is
   * raised as needed so that the smaller daughter does. Default 0.5 mm. */
  double TerminalRadius{ 0.5 };
  std::size_t   MaximumBranches{ 300 }; ///< cap on the number of branches (1 + 2 x splits)
  /** Split asymmetry: the ratio r2 / r1 of the smaller to the larger daughter
   * is uniform in [MinimumRadiusRatio, 1]. Default 0.5. Must be in (0, 1]. */
  double MinimumRadiusRatio{ 0.5 };
  /** Branch length = f x start radius with f uniform in [MinimumLengthFactor,
   * MaximumLengthFactor], and at least MinimumLength. Defaults 6, 12, 4 mm
   * (8 voxels of 0.5 mm). */
  double MinimumLengthFactor{ 6.0 };
  double MaximumLengthFactor{ 12.0 };
  double MinimumLength{ 4.0 };
  /** The radius falls linearly along each branch from r to (1 - Taper) r.
   * Default 0.05. Must be in [0, 0.5]. */
  double Taper{ 0.05 };
  /** Each branch is a polyline of NumberOfSegments equal segments; from the
   * second on, each turns by an angle uniform in [0, CurvatureDegrees] about
   * a random axis normal to it. Defaults 3 segments, 8 degrees. */
  std::size_t NumberOfSegments{ 3 };
  double      CurvatureDegrees{ 8.0 };
  /** Smallest gap (mm) between the surfaces of two branches that share no
   * node, and between adjacent branches away from their shared node.
   * Default 1 mm (2 voxels of 0.5 mm). */
  double Clearance{ 1.0 };
  /** Daughter pairs tried per split (each in a new random plane) before the
   * branch is left as a tip. Default 24. */
  std::size_t MaximumAttempts{ 24 };
};

/** What MakeMurrayTree did, for reports and tests. */
struct MurrayTreeStatistics
{
  std::size_t Splits{ 0 };          ///< junctions
  std::size_t Tips{ 0 };            ///< free ends other than the root's start
  std::size_t BlockedSplits{ 0 };   ///< branches left as tips because no daughter pair cleared
  std::size_t RejectedCandidates{ 0 }; ///< daughter pairs rejected by the clearance test
};

/** \brief A random binary vessel tree that follows Murray's law.
 *
 * The root branch starts at the origin along +z with radius RootRadius.
 * Branches are split largest first (start radius, then index) until no
 * branch can be split or MaximumBranches would be exceeded. A branch whose
 * end radius is r0 splits into daughters of start radii r1 >= r2 with
 * r2 = lambda r1 (lambda uniform in [MinimumRadiusRatio, 1], raised to keep
 * r2 >= TerminalRadius) and r0^3 = r1^3 + r2^3 (Murray's law, to
 * rounding); a branch with r0^3 < 2 TerminalRadius^3 stays a tip. The daughters leave the
 * parent's last direction at Murray's optimal angles
 *   cos theta1 = (r0^4 + r1^4 - r2^4) / (2 r0^2 r1^2),
 *   cos theta2 = (r0^4 + r2^4 - r1^4) / (2 r0^2 r2^2),
 * on either side, in a plane through the parent direction turned by a
 * random angle about it. A pair is accepted only if both daughters keep
 * Clearance from every other branch (surface to surface, union of balls),
 * and from their parent and sibling beyond 2.5 (r0 + Clearance) of arc
 * length; otherwise another plane and lengths are drawn, up to
 * MaximumAttempts times, after which the branch stays a tip.
 *
 * The result has TubeTree's semantics (linear radius per segment, union of
 * balls); its expected topology is Splits junctions, Tips + 1 endpoints, one
 * component, no cycle. All random numbers come from RandomSource(Seed), so
 * the tree is identical on every platform. Cost: each candidate is tested
 * against the branches whose bounding boxes come within reach, about
 * O(branches^2) segment tests in all (a 300-branch tree takes well under a
 * second).
 *
 * Throws std::invalid_argument on a non-positive radius or length, a
 * terminal radius larger than the root radius, a ratio outside (0, 1], a
 * taper outside [0, 0.5], MaximumLengthFactor < MinimumLengthFactor, no
 * segment, a negative clearance or curvature, or MaximumBranches < 1.
 * \sa MakeArteryVeinPair, MakeRightAngleBranch
 */
TubeTree
MakeMurrayTree(const MurrayTreeParameters & parameters, MurrayTreeStatistics * statistics = nullptr);

/** Parameters of MakeArteryVeinPair (mm, degrees). */
struct ArteryVeinParameters
{
  double Gap{ 1.0 };           ///< wall-to-wall gap; 0 = tangent, < 0 = overlap by -Gap
  double Length{ 40.0 };       ///< both trunks run along +z from z = 0 to z = Length
  double ArteryRadius{ 2.0 };  ///< constant along the trunk
  double VeinRadius{ 2.5 };    ///< constant along the trunk
  double BranchRadius{ 1.0 };  ///< side branches, tapering to 0.75 x this at their end
  double BranchLength{ 12.0 };
  double BranchAngleDegrees{ 45.0 }; ///< between a side branch and +z
};

/** \brief Two trees side by side, as an artery and its vein.
 *
 * The artery's trunk lies on x = -(ArteryRadius + Gap / 2), the vein's on
 * x = +(VeinRadius + Gap / 2), both along +z in the plane y = 0, so their
 * walls are Gap apart (or overlap by -Gap) along the whole length. Each trunk
 * has one side branch leaving away from the other tree (the artery's towards
 * -x at z = 0.35 Length, the vein's towards +x at z = 0.6 Length), so each
 * tree is a Y of 3 branches. Expected topology: 2 junctions, 6 endpoints, 2
 * components (the truth is two trees even when the walls touch). Throws
 * std::invalid_argument on non-positive sizes, an overlap deeper than the
 * thinner radius, or a branch angle outside [20, 90].
 */
TubeTree
MakeArteryVeinPair(const ArteryVeinParameters & parameters);

/** Parameters of MakeRightAngleBranch (mm). */
struct RightAngleBranchParameters
{
  double TrunkRadius{ 4.0 };
  double TrunkLength{ 40.0 };  ///< along +z, centred at the origin
  double BranchRadius{ 0.6 };  ///< constant
  double BranchLength{ 16.0 }; ///< along +x from the trunk axis at the origin
};

/** \brief A thin branch leaving a thick trunk at a right angle.
 *
 * The trunk runs along +z from (0, 0, -TrunkLength/2) to (0, 0,
 * TrunkLength/2), split at the origin into two branches; the thin branch runs
 * from the origin along +x. 1 junction, 3 endpoints. Throws
 * std::invalid_argument on non-positive sizes, BranchRadius >= TrunkRadius,
 * BranchLength <= TrunkRadius + 4 BranchRadius, or TrunkLength <= 4
 * TrunkRadius.
 */
TubeTree
MakeRightAngleBranch(const RightAngleBranchParameters & parameters = RightAngleBranchParameters());

} // namespace testing
} // namespace tubevote

#endif
