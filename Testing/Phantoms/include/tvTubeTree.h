/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvTubeTree_h
#define tvTubeTree_h

#include "itkPoint.h"
#include "itkVector.h"

#include <array>
#include <cstddef>
#include <utility>
#include <limits>
#include <vector>

namespace tubevote
{
namespace testing
{
using Point3 = itk::Point<double, 3>;
using Vector3 = itk::Vector<double, 3>;

/** One polyline of a TubeTree axis: vertices in mm with a radius (mm) at each
 * vertex; the radius varies linearly along each segment. A closed branch has
 * an implicit last segment from the last vertex back to the first. */
struct TubeBranch
{
  std::vector<Point3> Points;
  std::vector<double> Radii;
  bool                Closed{ false };

  std::size_t
  GetNumberOfSegments() const
  {
    return Closed ? Points.size() : Points.size() - 1;
  }
};

/** A point of the axis: where it is, the local radius, and where it lies in
 * the tree (branch, segment, parameter t in [0,1] in the segment, arc length
 * from the start of the branch). Direction is the unit direction of the
 * segment; SmoothTangent interpolates the vertex tangents (the mean of the
 * adjacent segment directions), which is what a smooth curve approximated by
 * the polyline would have. RadiusSlope is dr/ds on the segment. */
struct AxisPoint
{
  Point3      Position{ 0.0 };
  double      Radius{ 0.0 };
  std::size_t Branch{ 0 };
  std::size_t Segment{ 0 };
  double      T{ 0.0 };
  double      ArcLength{ 0.0 };
  Vector3     Direction{ 0.0 };
  Vector3     SmoothTangent{ 0.0 };
  double      RadiusSlope{ 0.0 };
};

/** The nearest axis point to a query point, and the Euclidean distance. */
struct AxisQuery
{
  AxisPoint Point;
  double    Distance{ std::numeric_limits<double>::infinity() };
};

/** Topology of the axis: junctions (nodes where >= 3 branch ends meet),
 * endpoints (free branch ends), connected components and independent cycles. */
struct TopologyCounts
{
  std::size_t Junctions{ 0 };
  std::size_t Endpoints{ 0 };
  std::size_t Components{ 0 };
  std::size_t Cycles{ 0 };
};

/** A node of the axis: the place where one or more branch ends meet (ends
 * closer than 1e-6 mm are merged). Radius is the largest branch radius there. */
struct AxisNode
{
  Point3                                         Position{ 0.0 };
  double                                         Radius{ 0.0 };
  std::vector<std::pair<std::size_t, bool>>      Ends; // (branch, true = last vertex)
  std::size_t
  GetDegree() const
  {
    return Ends.size();
  }
};

/** \brief The analytic truth of a tubular phantom: a set of axis polylines,
 * each vertex with a radius.
 *
 * The shape is a canal surface with *union-of-balls* semantics: the object is
 * the union over every axis point c of the ball of radius r(c) about c. Branch
 * ends that coincide form nodes (junctions); the radius varies linearly along
 * every segment. All lengths are in mm.
 *
 * Builders make the standard phantoms and store the topology the phantom is
 * meant to have (GetExpectedTopology()); ComputeTopology() derives it from the
 * branch ends, and the two agree for every builder.
 *
 * Queries are brute force over the segments: trees hold at most a few
 * thousand segments.
 */
class TubeTree
{
public:
  static constexpr std::size_t NoBranch = std::numeric_limits<std::size_t>::max();

  /** Adds a branch and returns its index. Throws std::invalid_argument when
   * the sizes differ, there are fewer than 2 points (3 if closed), a radius is
   * not positive and finite, or two consecutive points coincide. */
  std::size_t
  AddBranch(std::vector<Point3> points, std::vector<double> radii, bool closed = false);

  const std::vector<TubeBranch> &
  GetBranches() const
  {
    return m_Branches;
  }
  std::size_t
  GetNumberOfBranches() const
  {
    return m_Branches.size();
  }
  std::size_t
  GetNumberOfSegments() const;

  /** Axis length of one branch / of the whole tree (mm). */
  double
  GetBranchLength(std::size_t branch) const;
  double
  GetTotalLength() const;

  double
  GetMinimumRadius() const;
  double
  GetMaximumRadius() const;

  /** Axis-aligned bounding box of the object (all balls), mm. */
  void
  GetBounds(Point3 & lower, Point3 & upper) const;

  /** The axis point at arc length s (clamped to [0, length]) of a branch. */
  AxisPoint
  EvaluateBranch(std::size_t branch, double s) const;

  /** The nearest axis point to p (Euclidean), with its local radius, branch,
   * segment and parameter. Throws if the tree is empty. */
  AxisQuery
  FindClosestAxisPoint(const Point3 & p) const;

  /** Distance from p to the nearest axis point. */
  double
  DistanceToAxis(const Point3 & p) const
  {
    return this->FindClosestAxisPoint(p).Distance;
  }

  /** min over balls B(c, r(c)) of |p - c| - r(c): the exact distance to the
   * object for points outside, negative inside (for a cylinder, exactly
   * minus the depth). Branch excludeBranch, if given, is left out. */
  double
  CanalDistance(const Point3 & p, std::size_t excludeBranch = NoBranch) const;

  /** The same for one segment only. */
  double
  SegmentCanalDistance(const Point3 & p, std::size_t branch, std::size_t segment) const;

  /** True when p lies in the closed union of balls (CanalDistance <= 0). */
  bool
  IsInside(const Point3 & p) const
  {
    return this->CanalDistance(p) <= 0.0;
  }

  /** Samples every branch at uniform arc-length steps of at most `step` mm,
   * both ends included (a closed branch is not sampled twice at its seam).
   * Nodes shared by several branches appear once per branch. Throws if
   * step <= 0. */
  std::vector<AxisPoint>
  SampleAxis(double step) const;

  /** Nodes from merging branch ends (closed branches have none). */
  std::vector<AxisNode>
  GetNodes() const;

  /** Positions of the free ends (nodes of degree 1). */
  std::vector<Point3>
  GetEndpoints() const;

  /** Junctions / endpoints / components / cycles derived from the branches. */
  TopologyCounts
  ComputeTopology() const;

  /** The topology a builder intends; a user tree stores what the user sets. */
  void
  SetExpectedTopology(const TopologyCounts & counts)
  {
    m_ExpectedTopology = counts;
  }
  const TopologyCounts &
  GetExpectedTopology() const
  {
    return m_ExpectedTopology;
  }
  std::size_t
  GetExpectedNumberOfJunctions() const
  {
    return m_ExpectedTopology.Junctions;
  }
  std::size_t
  GetExpectedNumberOfEndpoints() const
  {
    return m_ExpectedTopology.Endpoints;
  }
  bool
  HasCycle() const
  {
    return m_ExpectedTopology.Cycles > 0;
  }

  // ----- Builders (mm). Every builder throws std::invalid_argument on
  // ----- non-positive sizes or a shape that would overlap itself.

  /** Straight cylinder of the given length and radius, centred on `centre`,
   * along `direction` (normalised). Defaults: 20 mm long, radius 2 mm,
   * along +z, centred at the origin. 2 endpoints. */
  static TubeTree
  MakeCylinder(double length = 20.0,
               double radius = 2.0,
               const Vector3 & direction = MakeVector(0.0, 0.0, 1.0),
               const Point3 &  centre = Point3(0.0));

  /** Truncated cone: radius r0 at the start, r1 at the end, linear between.
   * Defaults: 20 mm long, r0 = 3 mm, r1 = 1.5 mm, along +z, centred at the
   * origin. Requires |r1 - r0| < length. 2 endpoints. */
  static TubeTree
  MakeCone(double length = 20.0,
           double r0 = 3.0,
           double r1 = 1.5,
           const Vector3 & direction = MakeVector(0.0, 0.0, 1.0),
           const Point3 &  centre = Point3(0.0));

  /** Bent tube: an arc of a torus in the xy plane, centred at the origin,
   * from (R, 0, 0) counter-clockwise about +z over `angleDegrees`.
   * Defaults: R = 12 mm, r = 2 mm, 180 degrees. Requires R > r and an angle
   * in (0, 360). The arc is a polyline whose chord error is <= 0.2% of r.
   * 2 endpoints. */
  static TubeTree
  MakeTorusArc(double majorRadius = 12.0, double minorRadius = 2.0, double angleDegrees = 180.0);

  /** Closed torus in the xy plane centred at the origin. Defaults R = 12 mm,
   * r = 2 mm. No node, no endpoint, one cycle. */
  static TubeTree
  MakeTorus(double majorRadius = 12.0, double minorRadius = 2.0);

  /** Parameters of MakeYBranch (mm, degrees). */
  struct YBranchParameters
  {
    double TrunkLength{ 16.0 };   ///< trunk from (0,0,-TrunkLength) to the junction at the origin
    double TrunkRadius{ 2.0 };
    double DaughterLength{ 16.0 }; ///< both daughters
    double DaughterRadius1{ 1.5 }; ///< daughter bending towards +x
    double DaughterRadius2{ 1.5 }; ///< daughter bending towards -x
    double AngleDegrees{ 60.0 };   ///< angle between the daughters, symmetric about +z, in the xz plane
  };
  /** Y-branch: a trunk along +z and two straight daughters in the xz plane.
   * Radii are constant per branch. 1 junction, 3 endpoints. Requires an
   * angle in [35, 170] degrees and lengths >= 4 radii. */
  static TubeTree
  MakeYBranch(const YBranchParameters & parameters);
  static TubeTree
  MakeYBranch()
  {
    return MakeYBranch(YBranchParameters());
  }

  /** Parameters of MakeBinaryTree (mm, degrees). Level k has 2^k straight
   * branches of LevelLengths[k] and constant radius LevelRadii[k]. */
  struct BinaryTreeParameters
  {
    std::vector<double> LevelRadii{ 2.0, 1.4, 1.0 };
    std::vector<double> LevelLengths{ 16.0, 12.0, 10.0 };
    double              AngleDegrees{ 70.0 }; ///< angle between sibling branches
  };
  /** Binary tree: the root branch runs from (0,0,-LevelLengths[0]) to the
   * origin along +z; each branch splits into two children at +/- angle/2
   * from its direction, the bending plane turning by 90 degrees at every
   * level. With L levels: 2^(L-1) - 1 junctions and 2^(L-1) + 1 endpoints
   * (3 and 5 for the default three levels r, 0.7 r, 0.5 r). */
  static TubeTree
  MakeBinaryTree(const BinaryTreeParameters & parameters);
  static TubeTree
  MakeBinaryTree()
  {
    return MakeBinaryTree(BinaryTreeParameters());
  }

  /** Parameters of MakeHelix (mm). */
  struct HelixParameters
  {
    double HelixRadius{ 6.0 }; ///< radius of the helix axis about +z
    double Pitch{ 10.0 };      ///< rise per turn along +z
    double Turns{ 2.0 };
    double TubeRadius{ 1.5 };
  };
  /** Helix about +z starting at (HelixRadius, 0, 0), counter-clockwise.
   * Requires Pitch > 2 TubeRadius (coils apart) and a radius of curvature
   * larger than TubeRadius. 2 endpoints. */
  static TubeTree
  MakeHelix(const HelixParameters & parameters);
  static TubeTree
  MakeHelix()
  {
    return MakeHelix(HelixParameters());
  }

  static Vector3
  MakeVector(double x, double y, double z)
  {
    Vector3 v;
    v[0] = x;
    v[1] = y;
    v[2] = z;
    return v;
  }

private:
  struct Segment
  {
    Point3  A{ 0.0 };
    Vector3 U{ 0.0 }; // unit direction
    double  Length{ 0.0 };
    double  R0{ 0.0 };
    double  R1{ 0.0 };
  };
  Segment
  GetSegment(std::size_t branch, std::size_t segment) const;
  Vector3
  VertexTangent(std::size_t branch, std::size_t vertex) const;
  AxisPoint
  MakeAxisPoint(std::size_t branch, std::size_t segment, double t) const;

  std::vector<TubeBranch>          m_Branches;
  std::vector<std::vector<double>> m_Cumulative; // arc length at each vertex (+ closing vertex)
  TopologyCounts                   m_ExpectedTopology;
};
} // namespace testing
} // namespace tubevote

#endif
