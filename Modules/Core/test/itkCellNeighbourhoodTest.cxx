/*=========================================================================
 *  TubeVote: tests of the fixed-radius cell neighbourhood against brute
 *  force.
 *=========================================================================*/
#include "itkCellNeighbourhood.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace
{
template <unsigned int D>
using Points = std::vector<std::array<double, D>>;

// Every point's neighbours by the cells, as ids, against all pairs within
// the radius; each neighbour comes once, and the ranks of one query come
// in increasing order within each range.
template <unsigned int D>
void
ExpectSameAsBruteForce(const Points<D> & points, double radius, bool closed = true)
{
  const itk::TubeVoteDetail::CellNeighbourhood<D> cells(
    points.size(), radius, [&points](itk::SizeValueType i, unsigned int k) { return points[i][k]; }, closed);
  ASSERT_EQ(cells.GetNumberOfPoints(), points.size());
  std::set<itk::SizeValueType> ids;
  for (itk::SizeValueType r = 0; r < points.size(); ++r)
  {
    ids.insert(cells.GetPointAtRank(r));
  }
  ASSERT_EQ(ids.size(), points.size()) << "the ranks are a permutation of the ids";

  // Two values per rank, of both signs, for SumNeighbours.
  std::vector<double> payload(2 * points.size());
  for (itk::SizeValueType r = 0; r < points.size(); ++r)
  {
    const auto id = static_cast<double>(cells.GetPointAtRank(r));
    payload[2 * r] = 1.0 + id;
    payload[2 * r + 1] = std::sin(id);
  }
  typename itk::TubeVoteDetail::CellNeighbourhood<D>::RangesType ranges;
  std::size_t                                                   pairs = 0;
  for (itk::SizeValueType rank = 0; rank < points.size(); ++rank)
  {
    cells.NeighbourCells(rank, ranges);
    const itk::SizeValueType i = cells.GetPointAtRank(rank);
    std::vector<itk::SizeValueType> found;
    cells.ForEachNeighbour(rank, ranges, [&](itk::SizeValueType s) { found.push_back(cells.GetPointAtRank(s)); });
    const std::set<itk::SizeValueType> foundSet(found.begin(), found.end());
    EXPECT_EQ(foundSet.size(), found.size()) << "a neighbour visited twice";
    std::set<itk::SizeValueType> truth;
    for (itk::SizeValueType j = 0; j < points.size(); ++j)
    {
      double d2 = 0.0;
      for (unsigned int k = 0; k < D; ++k)
      {
        d2 += (points[i][k] - points[j][k]) * (points[i][k] - points[j][k]);
      }
      if (d2 < radius * radius || (closed && d2 == radius * radius))
      {
        truth.insert(j);
      }
    }
    ASSERT_EQ(foundSet, truth) << "point " << i;
    // The branch-free sum over the neighbours equals the visitor's sum in
    // the same order, bit for bit.
    double visited[2] = { 0.0, 0.0 };
    cells.ForEachNeighbour(rank, ranges, [&](itk::SizeValueType s) {
      visited[0] += payload[2 * s];
      visited[1] += payload[2 * s + 1];
    });
    double summed[2] = { 0.0, 0.0 };
    cells.SumNeighbours(rank, ranges, payload.data(), summed);
    EXPECT_EQ(summed[0], visited[0]) << "point " << i;
    EXPECT_EQ(summed[1], visited[1]) << "point " << i;
    pairs += truth.size();
    if (rank > 0 && cells.SameCell(rank, rank - 1))
    {
      typename itk::TubeVoteDetail::CellNeighbourhood<D>::RangesType previous;
      cells.NeighbourCells(rank - 1, previous);
      EXPECT_EQ(previous, ranges) << "points of one cell share their neighbour cells";
    }
  }
  EXPECT_GT(pairs, 2 * points.size()) << "the test must have neighbours to find";
}

template <unsigned int D>
Points<D>
RandomPoints(std::size_t n, double extent, unsigned int seed)
{
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  Points<D>                              points(n);
  for (auto & p : points)
  {
    for (unsigned int k = 0; k < D; ++k)
    {
      p[k] = u(rng);
    }
  }
  return points;
}

TEST(CellNeighbourhood, MatchesBruteForceIn3D)
{
  auto points = RandomPoints<3>(3000, 5.0, 1);
  // Points on a sphere too (a surface, as in use), and exact duplicates.
  std::mt19937                     rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 2000; ++i)
  {
    std::array<double, 3> p{ g(rng), g(rng), g(rng) };
    const double          norm = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (auto & c : p)
    {
      c *= 3.0 / norm;
    }
    points.push_back(p);
  }
  points.push_back(points[10]);
  ExpectSameAsBruteForce<3>(points, 0.8);
}

TEST(CellNeighbourhood, MatchesBruteForceIn2DAnd1D)
{
  ExpectSameAsBruteForce<2>(RandomPoints<2>(3000, 5.0, 3), 0.4);
  ExpectSameAsBruteForce<1>(RandomPoints<1>(2000, 5.0, 4), 0.02);
}

TEST(CellNeighbourhood, PointsAtExactlyTheRadiusAreNeighboursOfTheClosedBallOnly)
{
  // A grid of step 1 with radius 1: each inner point has its 6 face
  // neighbours, which lie on cell borders, in the closed ball and none in
  // the open one (only itself: the brute force's pair count check fails
  // there, so count directly).
  Points<3> points;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        points.push_back({ double(x), double(y), double(z) });
  ExpectSameAsBruteForce<3>(points, 1.0);
  const itk::TubeVoteDetail::CellNeighbourhood<3> open(
    points.size(), 1.0, [&points](itk::SizeValueType i, unsigned int k) { return points[i][k]; }, false);
  itk::TubeVoteDetail::CellNeighbourhood<3>::RangesType ranges;
  for (itk::SizeValueType rank = 0; rank < points.size(); ++rank)
  {
    open.NeighbourCells(rank, ranges);
    std::size_t count = 0;
    open.ForEachNeighbour(rank, ranges, [&](itk::SizeValueType s) {
      ++count;
      EXPECT_EQ(s, rank);
    });
    EXPECT_EQ(count, 1u);
  }
}

TEST(CellNeighbourhood, SampledSumsEstimateTheFullSums)
{
  // A square of 20 x 20 mm with 20 points per mm (160,000): about 1,260
  // neighbours within 1 mm and 3,360 candidates per point, so SampleStride
  // is 7; on a sparse one (4 per mm) it is 1, and a stride of 1 is the
  // full sum bit for bit.
  for (const double perMm : { 4.0, 20.0 })
  {
    Points<3>      points;
    const int      side = static_cast<int>(20.0 * perMm);
    std::mt19937   rng(5);
    std::uniform_real_distribution<double> jitter(-0.25, 0.25);
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        points.push_back({ (i + jitter(rng)) / perMm, (j + jitter(rng)) / perMm, 0.01 * jitter(rng) });
    const itk::TubeVoteDetail::CellNeighbourhood<3> cells(
      points.size(), 1.0, [&points](itk::SizeValueType i, unsigned int k) { return points[i][k]; });
    const itk::SizeValueType stride = cells.SampleStride();
    EXPECT_EQ(stride, static_cast<itk::SizeValueType>(std::ceil(cells.MeanCandidates() / cells.MaximumMeanCandidates)));
    EXPECT_EQ(stride, perMm > 10.0 ? 7u : 1u) << cells.MeanCandidates() << " candidates";
    std::vector<double> payload(2 * points.size());
    for (itk::SizeValueType r = 0; r < points.size(); ++r)
    {
      payload[2 * r] = 1.0;                                                       // counts the neighbours
      payload[2 * r + 1] = points[cells.GetPointAtRank(r)][0];                    // sums their x
    }
    itk::TubeVoteDetail::CellNeighbourhood<3>::RangesType ranges;
    double worst = 0.0;
    for (itk::SizeValueType rank = 0; rank < points.size(); rank += 7)
    {
      cells.NeighbourCells(rank, ranges);
      double full[2] = { 0.0, 0.0 }, one[2] = { 0.0, 0.0 }, sampled[2] = { 0.0, 0.0 };
      cells.SumNeighbours(rank, ranges, payload.data(), full);
      cells.SumNeighbours(rank, ranges, payload.data(), one, 1);
      cells.SumNeighbours(rank, ranges, payload.data(), sampled, stride);
      ASSERT_EQ(full[0], one[0]);
      ASSERT_EQ(full[1], one[1]);
      const auto & p = points[cells.GetPointAtRank(rank)];
      if (p[0] < 1.0 || p[0] > 19.0 || p[1] < 1.0 || p[1] > 19.0)
        continue; // the border's balls are cut
      worst = std::max(worst, std::abs(sampled[0] / full[0] - 1.0));
      // The sampled neighbours' mean x: the point's own x, as the full mean.
      EXPECT_NEAR(sampled[1] / sampled[0], full[1] / full[0], 0.05);
    }
    EXPECT_LT(worst, stride > 1 ? 0.1 : 1e-12) << "count of the neighbours, relative error";
  }
}

TEST(CellNeighbourhood, HugeExtentForTheRadiusStillFindsAll)
{
  // Two clusters 1e9 mm apart with a 1e-3 mm radius: more cells than the
  // key holds along x, so the cells grow; the answers must not change.
  Points<3> points = RandomPoints<3>(500, 2e-3, 5);
  for (std::size_t i = 0; i < 500; ++i)
  {
    auto p = points[i];
    p[0] += 1e9;
    points.push_back(p);
  }
  ExpectSameAsBruteForce<3>(points, 1e-3);
}
} // namespace
