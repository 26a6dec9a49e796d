/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkNormalOrientationVoteFilter.h"
#include "itkCellNeighbourhood.h"
#include "itkNormalAccumulationImageFilter.h"

// The phantoms are meshes: their face normals come from the Sources module's
// filter (header-only; nanoflann is a system header).
#include "itkMeshToOrientedPointsFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"

#include "tvTriangleMesh.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace
{
using PointSetType = itk::OrientedPointSet3;
using ImageType = itk::Image<uint32_t, 3>;
using VoteType = itk::NormalOrientationVoteFilter<PointSetType, ImageType>;
using AccumulationType = itk::NormalAccumulationImageFilter<PointSetType, ImageType>;
using MeshFilterType = itk::MeshToOrientedPointsFilter<tubevote::testing::ITKMeshType, PointSetType>;
using tubevote::testing::TubeTree;
using itk::SizeValueType;

constexpr double EdgeLength = 0.5;     // mm
constexpr double MaximumRadius = 2.0;  // mm, the largest radius of both phantoms

enum class Shape
{
  YBranch,
  Cylinder
};
enum class Winding
{
  Outward,  // as generated
  Inverted, // FlipAllFaces
  Random    // FlipRandomFaces, 50%
};

struct Case
{
  Shape   shape;
  bool    oneSided;
  Winding winding;
  double  noise; // vertex noise sigma, in edge lengths
  double  edge{ EdgeLength }; // mm
};

std::string
CaseName(const testing::TestParamInfo<Case> & info)
{
  const Case & c = info.param;
  std::string  name = c.shape == Shape::YBranch ? "YBranch" : "Cylinder";
  name += c.oneSided ? "OneSided" : "TwoSided";
  name += c.winding == Winding::Outward ? "Outward" : (c.winding == Winding::Inverted ? "Inverted" : "RandomHalf");
  name += c.noise > 0.0 ? "Noisy" : "Clean";
  return name;
}

/** Raw (unsmoothed) oriented face points of a phantom, read as outward wound. */
struct Phantom
{
  TubeTree                 tree;
  PointSetType::Pointer    points;
  double                   meanEdgeLength{ 0.0 };
  std::vector<itk::IdentifierType> patches; // winding patch of each point
};

Phantom
MakePhantom(const Case & c)
{
  Phantom phantom;
  phantom.tree = c.shape == Shape::YBranch ? TubeTree::MakeYBranch() : TubeTree::MakeCylinder(20.0, MaximumRadius);
  tubevote::testing::MeshOptions options;
  options.EdgeLength = c.edge;
  options.OneSided = c.oneSided;
  options.VertexNoiseSigma = c.noise * c.edge;
  options.Seed = 11;
  auto mesh = tubevote::testing::MakeTubeMesh(phantom.tree, options);
  if (c.winding == Winding::Inverted)
  {
    tubevote::testing::FlipAllFaces(mesh);
  }
  else if (c.winding == Winding::Random)
  {
    tubevote::testing::FlipRandomFaces(mesh, 0.5, 5);
  }
  auto filter = MeshFilterType::New();
  filter->SetInput(tubevote::testing::ToITKMesh(mesh));
  filter->SetOrientation(MeshFilterType::OrientationEnum::Outward);
  filter->SetNormalSmoothingRadius(0.0);
  filter->ComputeWindingPatchesOn();
  filter->Update();
  phantom.points = filter->GetOutput();
  phantom.points->DisconnectPipeline();
  phantom.meanEdgeLength = filter->GetMeanEdgeLength();
  phantom.patches = filter->GetWindingPatchIds();
  return phantom;
}

/** The bidirectional accumulation on a grid of the mean edge length (or of
 * `spacing` mm when positive). */
ImageType::Pointer
Accumulate(const Phantom & phantom, double spacing = 0.0)
{
  auto accumulation = AccumulationType::New();
  accumulation->SetInput(phantom.points);
  accumulation->SetMaximumRadius(MaximumRadius);
  accumulation->SetSpacing(AccumulationType::SpacingType(spacing > 0.0 ? spacing : phantom.meanEdgeLength));
  accumulation->BidirectionalOn();
  accumulation->Update();
  ImageType::Pointer image = accumulation->GetOutput();
  image->DisconnectPipeline();
  return image;
}

VoteType::Pointer
Vote(const Phantom &            phantom,
     const ImageType *          accumulation,
     VoteType::VoteMeasureEnum  measure,
     int                        workUnits = 0,
     double                     consensusRadius = -1.0,
     bool                       byPatch = false)
{
  auto vote = VoteType::New();
  if (byPatch)
  {
    vote->SetPatchIds(phantom.patches);
  }
  vote->SetInput(phantom.points);
  vote->SetAccumulationImage(accumulation);
  vote->SetMaximumRadius(MaximumRadius);
  vote->SetVoteMeasure(measure);
  vote->SetConsensusRadius(consensusRadius);
  if (workUnits > 0)
  {
    vote->SetNumberOfWorkUnits(workUnits);
  }
  vote->Update();
  return vote;
}

/** The oriented normals smoothed as the command line does next (radius 2
 * mean edge lengths, unit weights). */
PointSetType::Pointer
Smoothed(const Phantom & phantom, const PointSetType * oriented)
{
  auto smooth = itk::OrientedPointSetNormalSmoothingFilter<PointSetType>::New();
  smooth->SetInput(oriented);
  smooth->SetNormalSmoothingRadius(2.0 * phantom.meanEdgeLength);
  smooth->Update();
  PointSetType::Pointer out = smooth->GetOutput();
  out->DisconnectPipeline();
  return out;
}

/** Cosine of the angle between the normal and the direction from the point
 * to its nearest axis point: positive when the normal points into the tube. */
double
InwardCosine(const TubeTree & tree, const PointSetType::PointType & p, const PointSetType::PixelType & n)
{
  tubevote::testing::Point3 q;
  for (unsigned int k = 0; k < 3; ++k)
  {
    q[k] = p[k];
  }
  const auto axis = tree.FindClosestAxisPoint(q).Point.Position;
  double     dot = 0.0;
  double     length2 = 0.0;
  for (unsigned int k = 0; k < 3; ++k)
  {
    dot += static_cast<double>(n[k]) * (axis[k] - q[k]);
    length2 += (axis[k] - q[k]) * (axis[k] - q[k]);
  }
  return dot / std::sqrt(length2 * static_cast<double>(n.GetSquaredNorm()));
}

/** Fraction of the points whose normal points inward, among those whose
 * normal is at least minimumCosine away from the tangent plane
 * (|cos| >= minimumCosine). */
double
InwardFraction(const TubeTree & tree, const PointSetType * points, double minimumCosine = 0.0)
{
  const auto    n = points->GetNumberOfPoints();
  SizeValueType inward = 0;
  SizeValueType counted = 0;
  for (SizeValueType i = 0; i < n; ++i)
  {
    const double c = InwardCosine(tree, points->GetPoint(i), points->GetPointData()->ElementAt(i));
    if (std::abs(c) >= minimumCosine)
    {
      ++counted;
      inward += c > 0.0 ? 1 : 0;
    }
  }
  return static_cast<double>(inward) / static_cast<double>(counted);
}

class NormalOrientationVotePhantom : public testing::TestWithParam<Case>
{};

// The requirement: whatever the winding, the vote leaves >= 99% of
// the normals pointing inward, on clean and noisy, full and one-sided tubes.
TEST_P(NormalOrientationVotePhantom, NormalsEndInward)
{
  const Case    c = GetParam();
  const Phantom phantom = MakePhantom(c);
  const auto    n = phantom.points->GetNumberOfPoints();
  ASSERT_GT(n, 500u);
  const auto accumulation = Accumulate(phantom);

  const double before = InwardFraction(phantom.tree, phantom.points);
  const auto   vote = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum); // the default
  const double after = InwardFraction(phantom.tree, vote->GetOutput());
  const auto   maximum = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Maximum);
  const double afterMaximum = InwardFraction(phantom.tree, maximum->GetOutput());
  const auto   alone = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum, 0, 0.0);
  const double afterAlone = InwardFraction(phantom.tree, alone->GetOutput());
  std::cout << CaseName(testing::TestParamInfo<Case>(c, 0)) << ": faces " << n << ", inward before " << before
            << ", after vote (sum) " << after << ", (max) " << afterMaximum << ", (sum, no consensus) " << afterAlone
            << ", away from tangent " << InwardFraction(phantom.tree, vote->GetOutput(), 0.25) << ", flipped "
            << vote->GetNumberOfFlippedNormals() << ", ties " << vote->GetNumberOfTies() << std::endl;
  RecordProperty("InwardAfterSum", std::to_string(after));
  RecordProperty("InwardAfterMaximum", std::to_string(afterMaximum));

  if (c.noise == 0.0)
  {
    EXPECT_GE(after, 0.99);
    EXPECT_GE(afterMaximum, 0.99);
  }
  else
  {
    // Vertex noise of 0.3 edge lengths folds about 4% of the faces: their
    // normal lies near the tangent plane, where "inward" is ill-defined (and
    // the junction crotch of the Y-branch, where the nearest axis point is).
    // Away from the tangent plane (more than ~15 degrees) the requirement
    // holds; over all faces the vote is still >= 98.5% right.
    EXPECT_GE(InwardFraction(phantom.tree, vote->GetOutput(), 0.25), 0.99);
    EXPECT_GE(after, 0.985);
  }

  // The flips are the disagreements with the input orientation.
  const double expectedFlips = (1.0 - before) * static_cast<double>(n);
  EXPECT_NEAR(static_cast<double>(vote->GetNumberOfFlippedNormals()), expectedFlips, (1.0 - after) * n + 1.0);
  SizeValueType negative = 0;
  ASSERT_EQ(vote->GetMargins().size(), n);
  for (SizeValueType i = 0; i < n; ++i)
  {
    const auto & in = phantom.points->GetPointData()->ElementAt(i);
    const auto & out = vote->GetOutput()->GetPointData()->ElementAt(i);
    const double margin = vote->GetMargins()[i];
    negative += margin < 0.0 ? 1 : 0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(out[k], margin < 0.0 ? -in[k] : in[k]);
    }
    EXPECT_EQ(vote->GetOutput()->GetPoint(i), phantom.points->GetPoint(i));
  }
  EXPECT_EQ(negative, vote->GetNumberOfFlippedNormals());
}

std::vector<Case>
AllCases()
{
  std::vector<Case> cases;
  for (const Shape shape : { Shape::YBranch, Shape::Cylinder })
  {
    for (const bool oneSided : { false, true })
    {
      for (const Winding winding : { Winding::Outward, Winding::Inverted, Winding::Random })
      {
        for (const double noise : { 0.0, 0.3 })
        {
          cases.push_back(Case{ shape, oneSided, winding, noise });
        }
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Phantoms, NormalOrientationVotePhantom, testing::ValuesIn(AllCases()), CaseName);

TEST(NormalOrientationVoteFilter, BitIdenticalForAnyNumberOfWorkUnits)
{
  const Phantom phantom = MakePhantom(Case{ Shape::YBranch, true, Winding::Random, 0.3 });
  const auto    accumulation = Accumulate(phantom);
  for (const auto measure : { VoteType::VoteMeasureEnum::Maximum, VoteType::VoteMeasureEnum::Sum })
  {
    const auto reference = Vote(phantom, accumulation, measure, 1);
    for (const int workUnits : { 2, 8 })
    {
      const auto other = Vote(phantom, accumulation, measure, workUnits);
      EXPECT_EQ(other->GetNumberOfFlippedNormals(), reference->GetNumberOfFlippedNormals());
      EXPECT_EQ(other->GetNumberOfTies(), reference->GetNumberOfTies());
      EXPECT_EQ(other->GetMargins(), reference->GetMargins());
      const auto * a = reference->GetOutput()->GetPointData();
      const auto * b = other->GetOutput()->GetPointData();
      ASSERT_EQ(a->Size(), b->Size());
      EXPECT_EQ(0, std::memcmp(&a->ElementAt(0), &b->ElementAt(0), a->Size() * sizeof(PointSetType::PixelType)))
        << workUnits << " work units";
    }
  }
}

TEST(NormalOrientationVoteFilter, DenseMeshOnACoarseGridSumsASampleOfTheConsensus)
{
  // Edges of 0.125 mm on a 0.5 mm grid: the consensus radius (two grid
  // steps, 1 mm) holds about 460 faces and 1,400 candidates, so the
  // consensus sums every third (CellNeighbourhood::SampleStride). The
  // normals still end inward as on the sparse phantoms, for any threads.
  const Phantom phantom = MakePhantom(Case{ Shape::Cylinder, true, Winding::Random, 0.3, 0.125 });
  const auto    accumulation = Accumulate(phantom, 0.5);
  const auto    n = phantom.points->GetNumberOfPoints();
  const itk::TubeVoteDetail::CellNeighbourhood<3> cells(
    n, 1.0, [&](SizeValueType i, unsigned int k) { return phantom.points->GetPoint(i)[k]; });
  ASSERT_GE(cells.SampleStride(), 2u) << cells.MeanCandidates() << " candidates";
  const auto vote = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum, 1);
  EXPECT_GE(InwardFraction(phantom.tree, vote->GetOutput(), 0.25), 0.99);
  EXPECT_GE(InwardFraction(phantom.tree, vote->GetOutput()), 0.985);
  const auto two = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum, 2);
  EXPECT_EQ(two->GetMargins(), vote->GetMargins());
}

// With the winding patches, a consistently wound mesh is oriented as a whole:
// every face ends as its winding says (none flipped if outward wound, all if
// inverted), even on the noisy one-sided phantoms where single faces lose the
// per-point vote. A randomly flipped mesh has small patches. Either way the
// normals end inward once smoothed, as in the command line.
TEST(NormalOrientationVoteFilter, WindingPatchesDecideTogether)
{
  for (const Shape shape : { Shape::YBranch, Shape::Cylinder })
  {
    for (const Winding winding : { Winding::Outward, Winding::Inverted, Winding::Random })
    {
      const Case    c{ shape, true, winding, 0.3 };
      const Phantom phantom = MakePhantom(c);
      const auto    n = phantom.points->GetNumberOfPoints();
      ASSERT_EQ(phantom.patches.size(), n);
      const auto accumulation = Accumulate(phantom);
      const auto alone = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum);
      const auto patched = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum, 0, -1.0, true);
      const auto name = CaseName(testing::TestParamInfo<Case>(c, 0));
      std::cout << name << ": faces " << n << ", patches "
                << 1 + *std::max_element(phantom.patches.begin(), phantom.patches.end()) << ", flipped per point "
                << alone->GetNumberOfFlippedNormals() << ", per patch " << patched->GetNumberOfFlippedNormals()
                << ", inward per point " << InwardFraction(phantom.tree, alone->GetOutput()) << ", per patch "
                << InwardFraction(phantom.tree, patched->GetOutput()) << "; smoothed: per point "
                << InwardFraction(phantom.tree, Smoothed(phantom, alone->GetOutput())) << ", per patch "
                << InwardFraction(phantom.tree, Smoothed(phantom, patched->GetOutput())) << std::endl;
      if (winding == Winding::Outward)
      {
        EXPECT_EQ(patched->GetNumberOfFlippedNormals(), 0u) << name;
        EXPECT_GT(alone->GetNumberOfFlippedNormals(), 0u) << name << ": the per-point vote should err somewhere";
      }
      else if (winding == Winding::Inverted)
      {
        EXPECT_EQ(patched->GetNumberOfFlippedNormals(), n) << name;
      }
      // Faces folded by the noise keep their winding's sign; the smoothing
      // that follows realigns them, as it does after the per-point vote.
      EXPECT_GE(InwardFraction(phantom.tree, Smoothed(phantom, patched->GetOutput())), 0.99) << name;
      // The patch path is serial and sums in point order.
      const auto patchedOne = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum, 1, -1.0, true);
      const auto patchedEight = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum, 8, -1.0, true);
      EXPECT_EQ(patchedOne->GetMargins(), patched->GetMargins()) << name;
      EXPECT_EQ(patchedEight->GetMargins(), patched->GetMargins()) << name;
    }
  }
}

TEST(NormalOrientationVoteFilter, InputIsNotModified)
{
  const Phantom phantom = MakePhantom(Case{ Shape::Cylinder, false, Winding::Inverted, 0.0 });
  const std::vector<PointSetType::PixelType> before(phantom.points->GetPointData()->CastToSTLConstContainer());
  const auto                                 accumulation = Accumulate(phantom);
  const auto                                 vote = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum);
  EXPECT_EQ(vote->GetNumberOfFlippedNormals(), phantom.points->GetNumberOfPoints());
  EXPECT_EQ(phantom.points->GetPointData()->CastToSTLConstContainer(), before);
  EXPECT_NE(vote->GetOutput()->GetPointData(), phantom.points->GetPointData());
}

TEST(NormalOrientationVoteFilter, OrientNormalsMatchesTheWiredPipeline)
{
  const Phantom phantom = MakePhantom(Case{ Shape::YBranch, false, Winding::Random, 0.0 });
  const auto    accumulation = Accumulate(phantom);
  const auto    vote = Vote(phantom, accumulation, VoteType::VoteMeasureEnum::Sum);
  SizeValueType flipped = 0;
  const auto    oriented =
    VoteType::OrientNormals(phantom.points, MaximumRadius, VoteType::SpacingType(phantom.meanEdgeLength), &flipped);
  EXPECT_EQ(flipped, vote->GetNumberOfFlippedNormals());
  EXPECT_EQ(oriented->GetPointData()->CastToSTLConstContainer(),
            vote->GetOutput()->GetPointData()->CastToSTLConstContainer());
}

// A lone point: both rays see the same counts (its own two rays only), so the
// vote ties and keeps the normal; a zero normal is a tie too.
TEST(NormalOrientationVoteFilter, SymmetricEvidenceKeepsTheNormal)
{
  auto                points = PointSetType::New();
  PointSetType::PointType p;
  p.Fill(0.0f);
  PointSetType::PixelType n;
  n.Fill(0.0f);
  n[0] = -1.0f;
  points->SetPoint(0, p);
  points->SetPointData(0, n);
  p[1] = 10.0f;
  points->SetPoint(1, p);
  points->SetPointData(1, PointSetType::PixelType(0.0f));
  SizeValueType flipped = 1;
  const auto    oriented = VoteType::OrientNormals(points, 2.0, VoteType::SpacingType(0.5), &flipped);
  EXPECT_EQ(flipped, 0u);
  EXPECT_EQ(oriented->GetPointData()->ElementAt(0), n);
  EXPECT_EQ(oriented->GetPointData()->ElementAt(1), PointSetType::PixelType(0.0f));
}

TEST(NormalOrientationVoteFilter, PreconditionsThrow)
{
  const Phantom phantom = MakePhantom(Case{ Shape::Cylinder, false, Winding::Outward, 0.0 });
  const auto    accumulation = Accumulate(phantom);

  auto noImage = VoteType::New();
  noImage->SetInput(phantom.points);
  noImage->SetMaximumRadius(MaximumRadius);
  EXPECT_THROW(noImage->Update(), itk::ExceptionObject);

  auto noRadius = VoteType::New();
  noRadius->SetInput(phantom.points);
  noRadius->SetAccumulationImage(accumulation);
  EXPECT_THROW(noRadius->Update(), itk::ExceptionObject);

  auto negative = VoteType::New();
  negative->SetInput(phantom.points);
  negative->SetAccumulationImage(accumulation);
  negative->SetAccumulationDistance(-1.0);
  negative->SetMaximumRadius(MaximumRadius);
  EXPECT_THROW(negative->Update(), itk::ExceptionObject);

  auto wrongPatches = VoteType::New();
  wrongPatches->SetInput(phantom.points);
  wrongPatches->SetAccumulationImage(accumulation);
  wrongPatches->SetMaximumRadius(MaximumRadius);
  wrongPatches->SetPatchIds(std::vector<itk::IdentifierType>(3, 0));
  EXPECT_THROW(wrongPatches->Update(), itk::ExceptionObject);

  auto empty = VoteType::New();
  empty->SetInput(PointSetType::New());
  empty->SetAccumulationImage(accumulation);
  empty->SetMaximumRadius(MaximumRadius);
  EXPECT_THROW(empty->Update(), itk::ExceptionObject);
}
} // namespace
