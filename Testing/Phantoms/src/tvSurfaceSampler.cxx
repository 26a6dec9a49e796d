/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvSurfaceSampler.h"

#include "tvRandom.h"
#include "tvTubeRings.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tubevote
{
namespace testing
{
namespace
{
void
CheckOptions(const TubeTree & tree, const SamplingOptions & o)
{
  std::ostringstream os;
  if (tree.GetNumberOfBranches() == 0)
  {
    os << "SampleSurface: the tube tree is empty";
  }
  else if (!(o.Spacing > 0.0) || !std::isfinite(o.Spacing))
  {
    os << "SampleSurface: Spacing must be positive (got " << o.Spacing << ")";
  }
  else if (o.OneSided && !(o.ViewDirection.GetNorm() > 0.0))
  {
    os << "SampleSurface: ViewDirection must be non-zero when OneSided";
  }
  else if (o.PositionNoiseSigma < 0.0 || o.NormalNoiseSigma < 0.0)
  {
    os << "SampleSurface: noise sigmas must be >= 0 (got " << o.PositionNoiseSigma << ", " << o.NormalNoiseSigma
       << ")";
  }
  else if (o.HoleRadius < 0.0)
  {
    os << "SampleSurface: HoleRadius must be >= 0 (got " << o.HoleRadius << ")";
  }
  else
  {
    return;
  }
  throw std::invalid_argument(os.str());
}
} // namespace

std::vector<SurfaceSample>
SampleSurface(const TubeTree & tree, const SamplingOptions & options)
{
  CheckOptions(tree, options);
  const double               h = options.Spacing;
  const double               eps = 1e-9 * (1.0 + tree.GetMaximumRadius());
  std::vector<SurfaceSample> samples;

  // Lateral surface of every branch.
  for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
  {
    const std::vector<detail::Ring> rings = detail::MakeRings(tree, b, h);
    for (std::size_t i = 0; i < rings.size(); ++i)
    {
      const detail::Ring & ring = rings[i];
      const double         circumference = 2.0 * detail::Pi * ring.Radius * std::sqrt(1.0 - ring.Slope * ring.Slope);
      const auto           n = std::max<std::size_t>(3, static_cast<std::size_t>(std::ceil(circumference / h)));
      const double         dtheta = 2.0 * detail::Pi / static_cast<double>(n);
      const double         phase = (i % 2 == 1) ? 0.5 * dtheta : 0.0;
      for (std::size_t j = 0; j < n; ++j)
      {
        const double  theta = phase + dtheta * static_cast<double>(j);
        const Vector3 m = detail::RingNormal(ring, theta);
        SurfaceSample s;
        s.Position = ring.Centre + m * ring.Radius;
        if (tree.GetNumberOfBranches() > 1 && tree.CanalDistance(s.Position, b) < -eps)
        {
          continue; // inside another branch
        }
        s.InwardNormal = -m;
        s.Branch = b;
        samples.push_back(s);
      }
    }
  }

  // Uncovered parts of the balls at junctions (and at free ends with caps).
  for (const AxisNode & node : detail::SphereNodes(tree, options.FillJunctions, options.Caps))
  {
    const double area = 4.0 * detail::Pi * node.Radius * node.Radius;
    const auto   n = std::max<std::size_t>(12, static_cast<std::size_t>(std::ceil(area / (h * h))));
    for (const Vector3 & d : detail::FibonacciSphere(n))
    {
      SurfaceSample s;
      s.Position = node.Position + d * node.Radius;
      if (tree.CanalDistance(s.Position) < -eps)
      {
        continue;
      }
      s.InwardNormal = -d;
      samples.push_back(s);
    }
  }

  if (options.OneSided)
  {
    const Vector3              view = options.ViewDirection / options.ViewDirection.GetNorm();
    std::vector<SurfaceSample> kept;
    for (const auto & s : samples)
    {
      if (-(s.InwardNormal * view) > 0.0)
      {
        kept.push_back(s);
      }
    }
    samples.swap(kept);
  }

  RandomSource random(options.Seed);
  if (options.NumberOfHoles > 0 && !samples.empty())
  {
    std::vector<Point3> centres;
    for (std::size_t k = 0; k < options.NumberOfHoles; ++k)
    {
      centres.push_back(samples[random.Index(samples.size())].Position);
    }
    const double               r2 = options.HoleRadius * options.HoleRadius;
    std::vector<SurfaceSample> kept;
    for (const auto & s : samples)
    {
      bool inHole = false;
      for (const auto & c : centres)
      {
        inHole = inHole || s.Position.SquaredEuclideanDistanceTo(c) < r2;
      }
      if (!inHole)
      {
        kept.push_back(s);
      }
    }
    samples.swap(kept);
  }

  if (options.PositionNoiseSigma > 0.0)
  {
    for (auto & s : samples)
    {
      for (unsigned d = 0; d < 3; ++d)
      {
        s.Position[d] += random.Normal(options.PositionNoiseSigma);
      }
    }
  }
  if (options.NormalNoiseSigma > 0.0)
  {
    for (auto & s : samples)
    {
      const Vector3 & n = s.InwardNormal;
      const Vector3   helper = std::abs(n[0]) < 0.9 ? TubeTree::MakeVector(1, 0, 0) : TubeTree::MakeVector(0, 1, 0);
      Vector3         e1 = detail::Cross(n, helper);
      e1 /= e1.GetNorm();
      const Vector3 e2 = detail::Cross(n, e1);
      Vector3       perturbed = n + e1 * random.Normal(options.NormalNoiseSigma) + e2 * random.Normal(options.NormalNoiseSigma);
      s.InwardNormal = perturbed / perturbed.GetNorm();
    }
  }
  return samples;
}

itk::OrientedPointSet3::Pointer
SampleOrientedPoints(const TubeTree & tree, const SamplingOptions & options)
{
  const std::vector<SurfaceSample> samples = SampleSurface(tree, options);
  using PointSetType = itk::OrientedPointSet3;
  auto pointSet = PointSetType::New();
  auto points = PointSetType::PointsContainer::New();
  auto data = PointSetType::PointDataContainer::New();
  points->Reserve(samples.size());
  data->Reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    PointSetType::PointType     p;
    PointSetType::PixelType     n;
    for (unsigned d = 0; d < 3; ++d)
    {
      p[d] = static_cast<float>(samples[i].Position[d]);
      n[d] = static_cast<float>(samples[i].InwardNormal[d]);
    }
    points->SetElement(i, p);
    data->SetElement(i, n);
  }
  pointSet->SetPoints(points);
  pointSet->SetPointData(data);
  return pointSet;
}

} // namespace testing
} // namespace tubevote
