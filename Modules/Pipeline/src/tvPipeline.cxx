/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  RunPipeline: the one run that every front end calls (tvPipeline.h).
 *=========================================================================*/
#include "tvPipeline.h"
#include "tvIsotropicResampling.h"

#include "itkMultiThreaderBase.h"
#include "itkNormalOrientationVoteFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"
#include "itkOrientedPointsToCenterlineGraphFilter.h"
#include "tvInputError.h"
#include "tvMemoryBudget.h"
#include "tvPipelineSources.h"
#include "tvPipelineSteps.h"
#include "tvUsageError.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

namespace tubevote
{
namespace
{
using PointSet = itk::OrientedPointSet3;
using VoteFilter = itk::OrientedPointsToCenterlineGraphFilter<PointSet>;

bool
VotesOrientation(const PipelineParameters & p)
{
  return p.orientation == NormalOrientation::Auto || p.orientation == NormalOrientation::Winding;
}

/** ITK's global thread counts for the run, restored after it. */
class ScopedThreadCount
{
public:
  explicit ScopedThreadCount(unsigned threads)
    : m_Set(threads > 0)
  {
    if (!m_Set)
      return;
    m_Default = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
    m_Maximum = itk::MultiThreaderBase::GetGlobalMaximumNumberOfThreads();
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
    itk::MultiThreaderBase::SetGlobalMaximumNumberOfThreads(threads);
  }
  ~ScopedThreadCount()
  {
    if (!m_Set)
      return;
    itk::MultiThreaderBase::SetGlobalMaximumNumberOfThreads(m_Maximum);
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(m_Default);
  }
  ScopedThreadCount(const ScopedThreadCount &) = delete;
  ScopedThreadCount &
  operator=(const ScopedThreadCount &) = delete;

private:
  bool                    m_Set;
  itk::ThreadIdType       m_Default{ 0 };
  itk::ThreadIdType       m_Maximum{ 0 };
};

/** Meshes and clouds: the accumulation grid that NormalAccumulationImageFilter
 * derives from the points (its output information; nothing is allocated)
 * and the ray length. */
itk::ImageBase<3>::Pointer
DerivedVoteGrid(const PointSet * points, double rmax, double h, double & accumulationDistance)
{
  auto accumulation = itk::NormalAccumulationImageFilter<PointSet>::New();
  accumulation->SetInput(points);
  accumulation->SetMaximumRadius(rmax);
  itk::NormalAccumulationImageFilter<PointSet>::SpacingType spacing;
  spacing.Fill(h);
  accumulation->SetSpacing(spacing);
  accumulation->SetMaximumNumberOfBytes(std::numeric_limits<double>::infinity()); // checked here
  accumulation->UpdateOutputInformation();
  accumulationDistance = accumulation->GetEffectiveAccumulationDistance();
  const auto size = accumulation->GetOutput()->GetLargestPossibleRegion().GetSize();
  const double bytes = 4.0 * static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  if (size[0] == 0 || size[1] == 0 || size[2] == 0 || !(bytes <= MaximumMapBytes))
  {
    std::ostringstream s;
    s << std::setprecision(4) << "not enough memory: the vote's grid at " << h << " mm would be";
    for (int k = 0; k < 3; ++k)
      s << (k ? " x " : " ") << (size[k] > 0 ? std::to_string(size[k]) : std::string("1e15+"));
    s << " voxels, over the memory budget and the 2^38 voxels a map can address: use a coarser --grid-step or a "
         "smaller --rmax";
    throw UsageError(s.str());
  }
  auto grid = itk::ImageBase<3>::New();
  grid->CopyInformation(accumulation->GetOutput());
  grid->SetRegions(accumulation->GetOutput()->GetLargestPossibleRegion());
  return grid;
}

/** The memory check of a one-way vote before it runs, and its estimate
 * once it has run: the maps as the rays touch them (TouchedMapBytes). The
 * check takes the bound of one walk of the rays (BoundTouchedMapBytes) when
 * that fits the budget; the vote's own ray maxima then complete the figure
 * (RayMaximaMapBytes), which is TouchedMapBytes's without its two more
 * walks (0.06 s of a 0.4 s run on the 100k-face benchmark). Where the
 * bound does not fit, the exact count decides. */
class VoteMemoryCheck
{
public:
  VoteMemoryCheck(const PeakEstimate & peak, const PointSet * points, const itk::ImageBase<3> & grid, double dacc,
                  double budget)
    : m_Peak(peak)
  {
    const TouchedMapBound bound = BoundTouchedMapBytes(points, grid, dacc);
    if (peak.Bytes(bound.Bytes()) <= budget)
    {
      m_AccumulationBytes = bound.accumulationBytes;
      m_Checked = peak.Bytes(bound.Bytes());
    }
    else
    {
      m_ExactMapBytes = TouchedMapBytes(points, grid, dacc, false);
      m_Checked = peak.Check(m_ExactMapBytes, budget);
    }
  }

  /** The figure checked against the budget (an upper bound of Estimate). */
  double
  Checked() const
  {
    return m_Checked;
  }

  /** The estimate with the maps as the vote on `grid` touched them. */
  double
  Estimate(const VoteFilter::ConfidenceFilterType::RayMaximumContainer & maxima, const itk::ImageBase<3> & grid) const
  {
    if (m_ExactMapBytes >= 0.0)
      return m_Peak.Bytes(m_ExactMapBytes);
    return m_Peak.Bytes(m_AccumulationBytes + RayMaximaMapBytes(maxima.data(), maxima.size(), grid));
  }

private:
  PeakEstimate m_Peak;
  double       m_AccumulationBytes{ 0.0 };
  double       m_ExactMapBytes{ -1.0 };
  double       m_Checked{ 0.0 };
};

/** Meshes and clouds: the grid their vote derives, the graph's crop (the
 * points' box plus the dilation) and the dilation ball's voxels. */
struct PointsGrid
{
  itk::ImageBase<3>::Pointer grid;
  double                     dacc{ 0.0 };
  double                     size[3]{ 0.0, 0.0, 0.0 };
  double                     crop[3]{ 0.0, 0.0, 0.0 };
  double                     ball{ 0.0 };
};

PointsGrid
PointsVoteGrid(const PointSet * points, double rmax, double h, double dilation)
{
  PointsGrid g;
  g.grid = DerivedVoteGrid(points, rmax, h, g.dacc);
  const auto size = g.grid->GetLargestPossibleRegion().GetSize();
  double     lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (auto it = points->GetPoints()->Begin(); it != points->GetPoints()->End(); ++it)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], static_cast<double>(it.Value()[k]));
      hi[k] = std::max(hi[k], static_cast<double>(it.Value()[k]));
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    g.size[k] = static_cast<double>(size[k]);
    g.crop[k] = std::ceil((hi[k] - lo[k] + 2.0 * (dilation + h)) / h) + 1.0;
  }
  const double spacing[3] = { h, h, h };
  g.ball = BallVoxels(spacing, dilation);
  return g;
}

/** Memory check of the orientation vote of meshes and clouds (its
 * accumulation, both ways, on the grid their vote derives). */
void
CheckOrientationMemory(const PointSet * points, double rmax, double h, double dilation, double budget)
{
  const PointsGrid g = PointsVoteGrid(points, rmax, h, dilation);
  // Where even the whole grid fits, the rays are not walked to count its
  // pages (a third of the check's time on the 100k-face benchmark).
  try
  {
    CheckMemoryBudget(g.size, g.crop, g.ball, rmax, points->GetNumberOfPoints(), 0.0, budget, h,
                      4.0 * g.size[0] * g.size[1] * g.size[2]);
    return;
  }
  catch (const UsageError &)
  {
    // counted below
  }
  CheckMemoryBudget(g.size, g.crop, g.ball, rmax, points->GetNumberOfPoints(), 0.0, budget, h,
                    TouchedMapBytes(points, *g.grid, g.dacc, true));
}

/** Memory check of the vote of meshes and clouds, on the grid it derives. */
VoteMemoryCheck
CheckPointsMemory(const PointSet * points, double rmax, double h, double dilation, double extraBytes, double budget)
{
  const PointsGrid g = PointsVoteGrid(points, rmax, h, dilation);
  return VoteMemoryCheck(EstimatePeak(g.size, g.crop, g.ball, rmax, points->GetNumberOfPoints(), extraBytes, h),
                         points, *g.grid, g.dacc, budget);
}

/** Volumes: the accumulation on the image's own grid, cropped to the points
 * plus the ray length; then the memory check. */
VoteMemoryCheck
SetVolumeGrid(VoteFilter::AccumulationFilterType * accumulation, const VolumeImageType * inputGrid,
              const PointSet * points, double rmax, double h, double dilation, double extraBytes, double budget)
{
  const double dacc = accumulation->GetEffectiveAccumulationDistance();
  const auto   region = inputGrid->GetLargestPossibleRegion();
  itk::Index<3> lo, hi;
  lo.Fill(itk::NumericTraits<itk::IndexValueType>::max());
  hi.Fill(itk::NumericTraits<itk::IndexValueType>::NonpositiveMin());
  for (auto it = points->GetPoints()->Begin(); it != points->GetPoints()->End(); ++it)
  {
    itk::Point<double, 3> p;
    for (int k = 0; k < 3; ++k)
      p[k] = it.Value()[k];
    itk::Index<3> idx;
    inputGrid->TransformPhysicalPointToIndex(p, idx);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], idx[k]);
      hi[k] = std::max(hi[k], idx[k]);
    }
  }
  itk::ImageRegion<3> crop;
  for (int k = 0; k < 3; ++k)
  {
    const auto margin = static_cast<itk::IndexValueType>(std::ceil(dacc / inputGrid->GetSpacing()[k])) + 1;
    const auto first = std::max(lo[k] - margin, region.GetIndex()[k]);
    const auto last =
      std::min(hi[k] + margin, region.GetIndex()[k] + static_cast<itk::IndexValueType>(region.GetSize()[k]) - 1);
    crop.SetIndex(k, first);
    crop.SetSize(k, static_cast<itk::SizeValueType>(std::max<itk::IndexValueType>(last - first + 1, 1)));
  }
  itk::Point<double, 3> origin;
  inputGrid->TransformIndexToPhysicalPoint(crop.GetIndex(), origin);
  accumulation->SetSpacing(inputGrid->GetSpacing());
  accumulation->SetDirection(inputGrid->GetDirection());
  accumulation->SetOrigin(origin);
  accumulation->SetSize(crop.GetSize());
  double grid[3], graphCrop[3];
  for (int k = 0; k < 3; ++k)
  {
    grid[k] = static_cast<double>(crop.GetSize()[k]);
    graphCrop[k] = std::min(grid[k], static_cast<double>(hi[k] - lo[k] + 1) +
                                       2.0 * (std::ceil(dilation / inputGrid->GetSpacing()[k]) + 1.0));
  }
  const double spacing[3] = { inputGrid->GetSpacing()[0], inputGrid->GetSpacing()[1], inputGrid->GetSpacing()[2] };
  // The maps as the rays will make them resident (volumes vote one way).
  auto mapGrid = itk::ImageBase<3>::New();
  mapGrid->SetRegions(crop.GetSize());
  mapGrid->SetSpacing(inputGrid->GetSpacing());
  mapGrid->SetDirection(inputGrid->GetDirection());
  mapGrid->SetOrigin(origin);
  return VoteMemoryCheck(EstimatePeak(grid, graphCrop, BallVoxels(spacing, dilation), rmax, points->GetNumberOfPoints(),
                                      extraBytes, h),
                         points, *mapGrid, dacc, budget);
}

/** Automatic orientation: bidirectional accumulation, then the vote. */
PointSet::Pointer
VoteOrientation(const PointSet * points, const OrientedInput & in, double rmax, double h, PipelineSteps & steps)
{
  using Accumulation = itk::NormalAccumulationImageFilter<PointSet>;
  auto both = Accumulation::New();
  both->SetInput(points);
  both->SetMaximumRadius(rmax);
  Accumulation::SpacingType spacing;
  spacing.Fill(h);
  both->SetSpacing(spacing);
  both->SetBidirectional(true);
  both->SetMaximumNumberOfBytes(MaximumMapBytes); // the budget: CheckPointsMemory, before
  steps.Watch(both, "orientation rays");
  auto vote = itk::NormalOrientationVoteFilter<PointSet>::New();
  vote->SetInput(points);
  vote->SetAccumulationImage(both->GetOutput());
  vote->SetMaximumRadius(rmax);
  vote->SetPatchIds(in.patches); // empty unless winding: every point decides alone
  steps.Watch(vote, "orientation vote");
  vote->Update();
  PointSet::Pointer out = vote->GetOutput();
  out->DisconnectPipeline();
  return out;
}

/** Per face (meshes: area-weighted over its rays that found a maximum) or
 * per point: the distance to the ray maximum, NaN without one. */
std::vector<float>
Thickness(const VoteFilter::ConfidenceFilterType::RayMaximumContainer & maxima, const OrientedInput & in,
          PipelineInputKind kind)
{
  if (kind == PipelineInputKind::Mesh)
  {
    std::vector<double> sum(in.numberOfFaces, 0.0);
    std::vector<double> weight(in.numberOfFaces, 0.0);
    for (std::size_t i = 0; i < maxima.size() && i < in.faceIds.size(); ++i)
    {
      if (maxima[i].Offset >= 0 && in.faceIds[i] < sum.size())
      {
        sum[in.faceIds[i]] += in.weights[i] * maxima[i].Distance;
        weight[in.faceIds[i]] += in.weights[i];
      }
    }
    std::vector<float> thickness(in.numberOfFaces, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t f = 0; f < thickness.size(); ++f)
    {
      if (weight[f] > 0.0)
        thickness[f] = static_cast<float>(sum[f] / weight[f]);
    }
    return thickness;
  }
  std::vector<float> thickness(maxima.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < maxima.size(); ++i)
  {
    if (maxima[i].Offset >= 0)
      thickness[i] = maxima[i].Distance;
  }
  return thickness;
}

/** A copy of `graph` with every vertex Label set to `label`. */
itk::CenterlineGraph::Pointer
TagLabel(const itk::CenterlineGraph & graph, int label)
{
  auto tagged = itk::CenterlineGraph::New();
  tagged->DeepCopy(&graph);
  for (std::size_t v = 0; v < tagged->GetNumberOfVertices(); ++v)
  {
    auto vertex = tagged->GetVertex(v);
    vertex.Label = label;
    tagged->SetVertex(v, vertex);
  }
  return tagged;
}
} // namespace

ForegroundRule
MakeForegroundRule(const PipelineParameters & p)
{
  ForegroundRule rule;
  if (!std::isnan(p.threshold))
  {
    rule.mode = ForegroundRule::Mode::Threshold;
    rule.threshold = p.threshold;
    rule.insideBelow = p.insideBelow;
  }
  else if (!std::isnan(p.label))
  {
    rule.mode = ForegroundRule::Mode::Label;
    rule.label = static_cast<float>(p.label);
  }
  return rule;
}

PipelineInput
MakeMeshInput(const PipelineInput::MeshType * mesh, const std::string & name)
{
  PipelineInput input;
  input.kind = PipelineInputKind::Mesh;
  input.name = name;
  input.mesh = const_cast<PipelineInput::MeshType *>(mesh); // read only
  return input;
}

PipelineInput
MakePointCloudInput(const PipelineInput::PointSetType * points, bool hasNormals, const std::string & name)
{
  PipelineInput input;
  input.kind = PipelineInputKind::PointCloud;
  input.name = name;
  input.points = const_cast<PipelineInput::PointSetType *>(points); // read only (given normals are copied)
  input.hasNormals = hasNormals;
  return input;
}

void
VerifyPipelineParameters(const PipelineParameters & p)
{
  if (p.rmax < 0.0 || !std::isfinite(p.rmax))
  {
    throw UsageError("--rmax must be a positive radius in mm, got " + std::to_string(p.rmax));
  }
  if (p.gridStep < 0.0 || !std::isfinite(p.gridStep))
  {
    throw UsageError("--grid-step must be positive, got " + std::to_string(p.gridStep));
  }
  if (!std::isfinite(p.sampleSpacing))
  {
    throw UsageError("--sample-spacing must be a distance in mm (0: one ray per face), got " +
                     std::to_string(p.sampleSpacing));
  }
  if (!(p.confidenceThreshold >= 0.0 && p.confidenceThreshold <= 1.0))
  {
    throw UsageError("--confidence-threshold must be in [0, 1], got " + std::to_string(p.confidenceThreshold));
  }
}

std::size_t
PipelineStepCount(PipelineInputKind kind, const PipelineParameters & p)
{
  // Normals, accumulation, confidence, graph, clean-up, refinement; then
  // per kind: the r_max estimate and the four mask steps, or orientation (2)
  // and smoothing (a closed surface's mask steps come on top).
  std::size_t steps = (p.cleanup ? 4 : 3) + (p.refinement ? 1 : 0) + 1;
  if (kind == PipelineInputKind::Volume)
    steps += (p.rmax > 0.0 ? 0 : 1) + (p.cleanup ? 4 : 0);
  else
    steps += (VotesOrientation(p) || kind == PipelineInputKind::PointCloud ? 2 : 0) + 1;
  return steps;
}

PipelineResult
RunPipeline(const PipelineInput & input, const PipelineParameters & p, PipelineMonitor * monitor)
{
  VerifyPipelineParameters(p);
  if (input.kind != PipelineInputKind::Volume && !(p.rmax > 0.0))
  {
    throw UsageError("--rmax R (the largest tube radius, mm) is required for meshes and point clouds");
  }
  const ScopedThreadCount threads(p.threads);
  const double            budget = p.memoryBudget > 0.0 ? p.memoryBudget : DefaultMemoryBudget();
  PipelineSteps           steps(monitor, PipelineStepCount(input.kind, p));
  const PipelineInputKind kind = input.kind;

  // The input as oriented points.
  OrientedInput in;
  if (kind == PipelineInputKind::Mesh)
  {
    if (!input.mesh)
      throw InputError(input.name, "no mesh given");
    in = MeshToPoints(input, p, budget, steps);
  }
  else if (kind == PipelineInputKind::PointCloud)
  {
    if (!input.points)
      throw InputError(input.name, "no point cloud given");
    in = CloudToPoints(input, p, steps);
  }
  // What votes: the input, or for a volume on an anisotropic grid its
  // isotropic counterpart.
  PipelineInput volume = input;
  if (kind == PipelineInputKind::Volume)
  {
    if ((!input.volume && !input.mask) || !input.grid)
      throw InputError(input.name, "no volume given");
    const VolumeImageType::Pointer grid = VoteGrid(input, p);
    if (grid != input.grid)
    {
      steps.Begin("resample to isotropic");
      volume = ResampleVolumeInput(input, MakeForegroundRule(p), *grid, budget);
      steps.End();
      in = VolumeToPoints(volume, ResampledVolumeParameters(p), steps);
    }
    else
    {
      in = VolumeToPoints(input, p, steps);
    }
  }

  // Defaults that need the input.
  const double rmax = p.rmax > 0.0 ? p.rmax : in.automaticRadius;
  if (!(rmax > 0.0))
  {
    throw InputError(input.name, "cannot estimate r_max: the foreground has no interior");
  }
  double h = p.gridStep > 0.0 ? p.gridStep : in.gridStep;
  if (kind == PipelineInputKind::Volume)
  {
    // Volumes vote on their own grid (isotropic by now, unless nativeGrid).
    const auto & spacing = volume.volume ? volume.volume->GetSpacing() : volume.mask->GetSpacing();
    h = std::max({ spacing[0], spacing[1], spacing[2] });
  }
  if (!(h > 0.0) || !std::isfinite(h))
  {
    throw InputError(input.name, "cannot derive a grid step (all points coincide?)");
  }
  if (rmax > 1e4 * h)
  {
    throw UsageError("--rmax " + std::to_string(rmax) + " mm is absurd for a grid step of " + std::to_string(h) +
                     " mm (over 10000 voxels): check the units");
  }
  const double dilationDistance = p.dilation > 0.0 ? p.dilation : 2.0 * h;
  if (kind != PipelineInputKind::Volume)
  {
    double dacc = 0.0;
    DerivedVoteGrid(in.points, rmax, h, dacc); // the grid's size, before any work
  }

  // Orientation, then smoothing (meshes and clouds with given normals).
  PointSet::Pointer points = in.points;
  if (!in.oriented)
  {
    CheckOrientationMemory(points, rmax, h, dilationDistance, budget);
    points = VoteOrientation(points, in, rmax, h, steps);
  }
  // Default radius: 2 grid steps, but at least r_max / 10. On a fine mesh of
  // a noisy scan (sectionS0.1: 0.21 mm edges, r_max 8 mm) 2 edges are too
  // few, and the rays from the bumps converge into short sub-surface pieces
  // that break the axis; a tenth of the largest radius smooths the bumps
  // without rounding off the tube (Validation.md, case 3).
  const double smoothing = p.normalSmoothing >= 0.0 ? p.normalSmoothing : std::max(2.0 * h, 0.1 * rmax);
  const bool   smooths = kind == PipelineInputKind::Mesh || (kind == PipelineInputKind::PointCloud && in.givenNormals);
  if (smoothing > 0.0 && smooths)
  {
    auto smooth = itk::OrientedPointSetNormalSmoothingFilter<PointSet>::New();
    smooth->SetInput(points);
    smooth->SetNormalSmoothingRadius(smoothing);
    smooth->SetWeights(in.weights);
    steps.Watch(smooth, "normal smoothing");
    smooth->Update();
    points = smooth->GetOutput();
    points->DisconnectPipeline();
  }
  steps.ThrowIfAborted();
  // The memory check of meshes and clouds, with the normals that will vote.
  std::optional<VoteMemoryCheck> memory;
  double                         maskBytes = 0.0;
  if (kind != PipelineInputKind::Volume)
  {
    memory = CheckPointsMemory(points, rmax, h, dilationDistance, p.extraPeakBytes, budget);
  }
  if (kind == PipelineInputKind::Mesh && p.cleanup)
  {
    // A closed surface bounds an inside, which then plays the segmentation's
    // part in the mask steps (Validation.md, "Vessel and airway trees").
    in.mask = MeshInsideMask(*input.mesh, *points, h, budget - memory->Checked(), in.notes);
    if (in.mask)
    {
      maskBytes = static_cast<double>(in.mask->GetLargestPossibleRegion().GetNumberOfPixels());
    }
  }

  // The vote.
  auto vote = VoteFilter::New();
  vote->SetInput(points);
  vote->SetMaximumRadius(rmax);
  auto * accumulation = vote->GetAccumulationFilter();
  accumulation->SetMaximumNumberOfBytes(MaximumMapBytes); // the budget: the checks above and below
  if (kind == PipelineInputKind::Volume)
  {
    memory = SetVolumeGrid(accumulation, volume.grid, points, rmax, h, dilationDistance, p.extraPeakBytes, budget);
  }
  else
  {
    VoteFilter::AccumulationFilterType::SpacingType spacing;
    spacing.Fill(h);
    accumulation->SetSpacing(spacing);
  }
  vote->GetConfidenceFilter()->SetMinimumAccumulation(p.minimumAccumulation);
  auto * graph = vote->GetGraphFilter();
  graph->SetConfidenceThreshold(p.confidenceThreshold);
  graph->SetDilationDistance(p.dilation);
  graph->SetGeodesicInterval(p.geodesicInterval);
  graph->SetStartRule(p.startRule == GraphStartRule::MaximumRadius
                        ? VoteFilter::GraphFilterType::StartRuleEnum::MaximumRadius
                        : VoteFilter::GraphFilterType::StartRuleEnum::MaximumAccumulation);
  vote->SetCleanup(p.cleanup);
  if (in.mask && p.cleanup)
  {
    // Components that the foreground connects are joined inside it.
    vote->SetForegroundMask(in.mask);
  }
  else if (kind == PipelineInputKind::Mesh && in.surfacePieces.size() == points->GetNumberOfPoints())
  {
    // Without an inside, those that one piece of the surface votes for,
    // and the vertices it surrounds go to their inscribed circle's centre.
    vote->GetSurfaceBridgingFilter()->SetSurfaceLabels(in.surfacePieces);
    vote->SetSurfaceCentering(true);
  }
  auto * cleanup = vote->GetCleanupFilter();
  cleanup->SetSpurLengthFactor(p.spurFactor);
  cleanup->SetMaximumGapFactor(p.gapFactor);
  cleanup->SetMaximumGapAngle(p.gapAngle);
  cleanup->SetMinimumComponentLength(p.minLength);
  steps.Watch(accumulation, "accumulation");
  steps.Watch(vote->GetConfidenceFilter(), "confidence");
  steps.Watch(graph, "geodesic graph");
  steps.Watch(cleanup, "clean-up");
  if (vote->GetForegroundMask() != nullptr && p.cleanup)
  {
    // The steps that follow the mask (their own time on thick objects).
    steps.Watch(vote->GetForegroundBridgingFilter(), "mask bridging");
    steps.Watch(vote->GetEndpointExtensionFilter(), "tip extension");
    steps.Watch(vote->GetBranchRecoveryFilter(), "branch recovery");
    steps.Watch(vote->GetForegroundCenteringFilter(), "mask centring");
  }
  vote->SetRefinement(p.refinement);
  auto * refinement = vote->GetRefinementFilter();
  if (p.refinement)
    steps.Watch(refinement, "refinement");
  // The maps are final once the confidence has run.
  PipelineMaps maps;
  vote->GetConfidenceFilter()->AddObserver(itk::EndEvent(), [&](const itk::EventObject &) {
    maps.accumulation = vote->GetAccumulationFilter()->GetOutput();
    maps.confidence = vote->GetConfidenceFilter()->GetConfidenceOutput();
    maps.radius = vote->GetConfidenceFilter()->GetRadiusOutput();
    maps.votedRegion = vote->GetConfidenceFilter()->GetVotedRegion();
    if (monitor)
      monitor->SetMaps(maps);
  });
  vote->Update();

  PipelineResult result;
  itk::CenterlineGraph::Pointer output = vote->GetOutput();
  // A label: every vertex carries it (the Label of the outputs; issue 8).
  if (kind == PipelineInputKind::Volume && !std::isnan(p.label) && std::isnan(p.threshold))
    result.graph = TagLabel(*output, static_cast<int>(std::lround(p.label)));
  else
    result.graph = output;
  if (p.keepMaps)
    result.maps = maps;
  result.points = points;
  result.thickness = Thickness(vote->GetRayMaxima(), in, kind);
  result.branches = itk::MeasureBranches(result.graph, p.referenceAxis);
  result.components = itk::SummarizeComponents(result.graph);

  PipelineSummary & s = result.summary;
  s.kind = kind;
  s.numberOfPoints = points->GetNumberOfPoints();
  s.gridStep = h;
  s.rmax = rmax;
  s.rmaxEstimated = !(p.rmax > 0.0);
  s.accumulationDistance = accumulation->GetEffectiveAccumulationDistance();
  s.normalSmoothing = smooths ? smoothing : 0.0;
  s.sampleSpacing = in.sampleSpacing;
  s.dilation = graph->GetEffectiveDilationDistance();
  s.geodesicInterval = graph->GetEffectiveGeodesicInterval();
  s.gridSize = vote->GetAccumulationOutput()->GetLargestPossibleRegion().GetSize();
  s.centerlineVoxels = graph->GetNumberOfCenterlineVoxels();
  s.minimumComponentSize = graph->GetMinimumComponentSize();
  s.maximumNumberOfComponents = graph->GetMaximumNumberOfComponents();
  s.componentsExtracted = graph->GetNumberOfComponents();
  s.componentsDroppedBySize = graph->GetNumberOfDroppedComponents();
  s.componentsDroppedByLength = p.cleanup ? cleanup->GetNumberOfDroppedComponents() : 0;
  s.gapsBridged = p.cleanup ? cleanup->GetNumberOfBridges() : 0;
  s.spursPruned = cleanup->GetNumberOfPrunedBranches();
  s.junctionsMerged = cleanup->GetNumberOfMergedJunctions();
  s.foregroundMask = vote->GetForegroundMask() != nullptr;
  s.sheetVerticesRemoved = p.cleanup ? vote->GetSheetPruningFilter()->GetNumberOfRemovedVertices() : 0;
  s.foregroundBridges = s.foregroundMask ? vote->GetForegroundBridgingFilter()->GetNumberOfBridges() : 0;
  s.surfaceBridges = p.cleanup && !in.mask ? vote->GetSurfaceBridgingFilter()->GetNumberOfBridges() : 0;
  s.surfaceCenteredVertices =
    p.cleanup && !in.mask && vote->GetSurfaceCentering() ? vote->GetSurfaceCenteringFilter()->GetNumberOfMovedVertices() : 0;
  s.recoveredBranches = s.foregroundMask ? vote->GetBranchRecoveryFilter()->GetNumberOfRecoveredBranches() : 0;
  s.meshInsideMask = s.foregroundMask && kind == PipelineInputKind::Mesh;
  s.verticesMoved = refinement->GetNumberOfMovedVertices();
  s.medianDisplacement = refinement->GetMedianDisplacement();
  s.estimatedPeakBytes = memory->Estimate(vote->GetRayMaxima(), *vote->GetAccumulationOutput()) + maskBytes;
  s.memoryBudget = budget;
  s.notes = in.notes;
  s.stepTimes = steps.GetTimes();
  return result;
}
} // namespace tubevote
