/*=========================================================================
 *  libFuzzer target: oriented points -> accumulation -> confidence ->
 *  geodesic graph -> clean-up, on fuzzed points. The first 8 bytes give
 *  r_max and the grid step; then 24 bytes per point (float x y z nx ny nz).
 *  Any input must give a graph or an itk::ExceptionObject naming the
 *  problem; the graph must be self-consistent.
 *=========================================================================*/
#include "itkOrientedPointsToCenterlineGraphFilter.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 8 + 24)
  {
    return 0;
  }
  float rmax = 0.0f;
  float step = 0.0f;
  std::memcpy(&rmax, data, 4);
  std::memcpy(&step, data + 4, 4);
  // Keep grids small so each run is fast: the budget below refuses the rest.
  const std::size_t n = std::min<std::size_t>((size - 8) / 24, 4000);
  auto              points = itk::OrientedPointSet3::New();
  for (std::size_t i = 0; i < n; ++i)
  {
    float v[6];
    std::memcpy(v, data + 8 + 24 * i, 24);
    itk::OrientedPointSet3::PointType p;
    itk::OrientedPointSet3::PixelType normal;
    for (int k = 0; k < 3; ++k)
    {
      p[k] = v[k];
      normal[k] = v[3 + k];
    }
    points->SetPoint(i, p);
    points->SetPointData(i, normal);
  }
  using Filter = itk::OrientedPointsToCenterlineGraphFilter<itk::OrientedPointSet3>;
  auto filter = Filter::New();
  filter->SetInput(points);
  filter->SetMaximumRadius(rmax);
  Filter::AccumulationFilterType::SpacingType spacing;
  spacing.Fill(std::isfinite(step) && step > 0.0f ? step : 1.0f);
  filter->GetAccumulationFilter()->SetSpacing(spacing);
  // 16 MiB: grids of a few million voxels at most. At 64 MiB a 16 M-voxel
  // grid took 28 s per input under ASan, which libFuzzer counts as a hang.
  filter->GetAccumulationFilter()->SetMaximumNumberOfBytes(16.0 * 1024 * 1024);
  filter->SetNumberOfWorkUnits(1);
  try
  {
    filter->Update();
  }
  catch (const itk::ExceptionObject &)
  {
    return 0;
  }
  const itk::CenterlineGraph * graph = filter->GetOutput();
  for (const auto & e : graph->GetEdges())
  {
    if (e.first >= graph->GetNumberOfVertices() || e.second >= graph->GetNumberOfVertices() || e.first == e.second)
    {
      std::abort();
    }
  }
  for (const auto & v : graph->GetVertices())
  {
    if (!std::isfinite(v.Position[0]) || !std::isfinite(v.Radius) || v.Radius < 0.0)
    {
      std::abort();
    }
  }
  return 0;
}
