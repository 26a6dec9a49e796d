/*=========================================================================
 *  TubeVote command line: `tubevote centerline`.
 *
 *  Wires the library: input file -> oriented points (Sources) -> automatic
 *  orientation and normal smoothing -> accumulation, confidence, graph and
 *  clean-up (OrientedPointsToCenterlineGraphFilter) -> files, written to
 *  temporary names and renamed only when all of them are written.
 *=========================================================================*/
#include "tvCenterlineCommand.h"

#include "itkCenterlineGraphMeasurements.h"
#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkLazyZeroImageContainer.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMath.h"
#include "itkMeshToOrientedPointsFilter.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"
#include "itkNormalOrientationVoteFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"
#include "itkOrientedPointsToCenterlineGraphFilter.h"
#include "itkPointCloudNormalEstimationFilter.h"
#include "itkSegmentationToOrientedPointsFilter.h"
#include "itkImageAlgorithm.h"
#include "itkRegionOfInterestImageFilter.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"
#include "itkTriangleMeshToInsideMaskImageFilter.h"
#include "tvBranchLabelMap.h"
#include "tvBranchTableIO.h"
#include "tvCenterlineGraphIO.h"
#include "tvImageIO.h"
#include "tvInputError.h"
#include "tvInputKind.h"
#include "tvInterrupt.h"
#include "tvLabels.h"
#include "tvMeshIO.h"
#include "tvNrrdOnGridWriter.h"
#include "tvOutputTransaction.h"
#include "tvPointCloudIO.h"
#include "tvProgress.h"
#include "tvThicknessIO.h"
#include "tvRender.h"

#include "itksys/SystemInformation.hxx"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <unistd.h>

namespace tubevote
{
namespace fs = std::filesystem;
using PointSet = itk::OrientedPointSet3;
using FloatImage = itk::Image<float, 3>;
using CountImage = itk::Image<uint32_t, 3>;
using VoteFilter = itk::OrientedPointsToCenterlineGraphFilter<PointSet>;

namespace
{

/** "8G", "512M", "300k" or a plain number of bytes. */
double
ParseBytes(const std::string & text)
{
  std::size_t  used = 0;
  double       value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception &)
  {
    throw UsageError("--max-memory: cannot read '" + text + "' (use e.g. 8G, 512M or a number of bytes)");
  }
  std::string unit = Lower(text.substr(used));
  double      scale = 1.0;
  if (unit == "k" || unit == "kb" || unit == "kib")
    scale = 1024.0;
  else if (unit == "m" || unit == "mb" || unit == "mib")
    scale = 1024.0 * 1024.0;
  else if (unit == "g" || unit == "gb" || unit == "gib")
    scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "t" || unit == "tb" || unit == "tib")
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else if (!unit.empty() && unit != "b")
    throw UsageError("--max-memory: unknown unit '" + unit + "' in '" + text + "'");
  if (!(value > 0.0) || !std::isfinite(value))
  {
    throw UsageError("--max-memory must be positive, got '" + text + "'");
  }
  return value * scale;
}

/** Default memory budget: 3/4 of the physical memory. */
double
DefaultMemoryBudget()
{
  itksys::SystemInformation info;
  info.RunMemoryCheck();
  const double mib = static_cast<double>(info.GetTotalPhysicalMemory());
  return mib > 0 ? 0.75 * mib * 1024.0 * 1024.0 : 8.0 * 1024.0 * 1024.0 * 1024.0;
}

/** Mean distance of each point to its nearest neighbour (nanoflann). */
double
MeanNearestNeighbourDistance(const PointSet * points)
{
  std::vector<double> xyz;
  const auto          n = points->GetNumberOfPoints();
  xyz.reserve(3 * n);
  for (auto it = points->GetPoints()->Begin(); it != points->GetPoints()->End(); ++it)
  {
    for (int k = 0; k < 3; ++k)
    {
      xyz.push_back(it.Value()[k]);
    }
  }
  itk::TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &xyz };
  itk::TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  double sum = 0.0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    std::size_t ids[2];
    double      d2[2];
    if (tree.knnSearch(&xyz[3 * i], 2, ids, d2) == 2 && d2[1] > 0.0)
    {
      sum += std::sqrt(d2[1]);
      ++counted;
    }
  }
  if (counted == 0)
  {
    throw InputError("the point cloud has no two distinct points: cannot derive a grid step");
  }
  return sum / static_cast<double>(counted);
}

/** The loaded input as oriented points, plus what the outputs need. */
struct LoadedInput
{
  InputKind                   kind{ InputKind::Mesh };
  PointSet::Pointer           points;     // normals of any sign when orientation is automatic
  bool                        oriented{ false };
  bool                        givenNormals{ false }; // point clouds: normals came from the file
  TriangleMeshType::Pointer   mesh;       // meshes only
  std::vector<itk::IdentifierType> faceIds;
  std::vector<double>         weights;    // face areas for the normal smoothing
  std::vector<itk::IdentifierType> patches; // meshes: winding patch of each point, for the orientation vote
  std::size_t                 numberOfFaces{ 0 };
  double                      sampleSpacing{ 0.0 }; // meshes: the face sampling in use (0: one ray per face)
  double                      gridStep{ 0.0 };
  FloatImage::Pointer         grid;       // volumes only: the input's grid (no pixels)
  FloatImage::Pointer         volume;     // volumes only: the foreground box, as float
  itk::Image<uint8_t, 3>::Pointer mask;   // volumes: the foreground (1) on that box plus one voxel; closed meshes: the inside
  double                      automaticRadius{ 0.0 };
  std::vector<std::string>    notes;
};

/** Meshes and clouds with normals: whether the normals' signs are voted
 * (auto, winding) rather than given (outward, inward). */
bool
VotesOrientation(const CenterlineOptions & o)
{
  return o.orientation == "auto" || o.orientation == "winding";
}

void
LoadMesh(const std::string & path, const CenterlineOptions & o, double budget, StepReporter & steps, LoadedInput & in)
{
  steps.Begin("read mesh");
  MeshReadReport report;
  in.mesh = ReadTriangleMesh(path, &report);
  in.numberOfFaces = report.numberOfTriangles;
  steps.End();
  if (report.numberOfDegenerateFaces > 0)
  {
    in.notes.push_back("skipped " + std::to_string(report.numberOfDegenerateFaces) + " degenerate faces");
  }
  using MeshFilter = itk::MeshToOrientedPointsFilter<TriangleMeshType, PointSet>;
  auto faces = MeshFilter::New();
  faces->SetInput(in.mesh);
  faces->SetOrientation(o.orientation == "inward" ? MeshFilter::OrientationEnum::Inward
                                                  : MeshFilter::OrientationEnum::Outward);
  faces->SetNormalSmoothingRadius(0.0); // smoothing runs after the orientation
  faces->SetComputeWindingPatches(o.orientation == "winding");
  faces->SetMaximumSampleSpacing(o.sampleSpacing >= 0.0 ? o.sampleSpacing : 0.0);
  // Refuse a sampling whose rays alone would not fit in the memory budget
  // (each costs about 200 bytes through the pipeline).
  faces->SetMaximumNumberOfSamples(static_cast<itk::SizeValueType>(std::max(1.0, budget / 200.0)));
  steps.Watch(faces, "face normals");
  faces->Update();
  // Default sampling: one ray per face (the paper) at the default grid, the
  // mean edge length; rays at most 2 grid steps apart when --grid-step is
  // finer than the mesh, where one ray per face leaves too few rays per
  // voxel (Validation.md, case 5). That case runs the faces again.
  if (o.sampleSpacing < 0.0 && o.gridStep > 0.0 && o.gridStep < faces->GetMeanEdgeLength())
  {
    faces->SetMaximumSampleSpacing(2.0 * o.gridStep);
    faces->Update();
  }
  in.points = faces->GetOutput();
  in.faceIds = faces->GetFaceIds();
  in.weights = faces->GetFaceAreas();
  in.oriented = !VotesOrientation(o);
  in.patches = faces->GetWindingPatchIds(); // empty unless --orientation winding
  in.gridStep = faces->GetMeanEdgeLength();
  in.sampleSpacing = faces->GetEffectiveSampleSpacing();
  if (faces->GetNumberOfSampledFaces() > 0)
  {
    in.notes.push_back(std::to_string(faces->GetNumberOfSampledFaces()) + " faces larger than the sample spacing (" +
                       std::to_string(faces->GetEffectiveSampleSpacing()) + " mm) cast several rays: " +
                       std::to_string(in.points->GetNumberOfPoints()) + " rays in all");
  }
}

/** Meshes: the inside of a closed surface as a mask on a grid of step h,
 * for the mask steps of the graph (bridging, tip extension, centering).
 * None (with a note saying why) when the surface has a border (an open end
 * or a hole gives no reliable inside), when the mask would not fit in the
 * memory left, or when the oriented normals do not point into it (the
 * surface is, e.g., the inner wall of a pipe). */
itk::Image<uint8_t, 3>::Pointer
MeshInsideMask(const TriangleMeshType & mesh, const PointSet & points, double h, double bytesLeft,
               std::vector<std::string> & notes)
{
  using Filter = itk::TriangleMeshToInsideMaskImageFilter<TriangleMeshType, itk::Image<uint8_t, 3>>;
  if (!Filter::IsClosed(&mesh))
    return nullptr;
  auto inside = Filter::New();
  inside->SetInput(&mesh);
  inside->SetSpacing(h);
  const auto   size = inside->ComputeOutputSize();
  const double voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  if (!(voxels <= bytesLeft))
  {
    notes.push_back("closed surface: its inside mask (" + std::to_string(static_cast<long long>(voxels / 1e6)) +
                    " MB) exceeds the memory budget left, so the mask steps are skipped");
    return nullptr;
  }
  inside->Update();
  auto mask = inside->GetOutput();
  // The inward normals must point into the inside: sample one grid step in.
  std::size_t agree = 0, total = 0;
  for (auto it = points.GetPoints()->Begin(); it != points.GetPoints()->End(); ++it)
  {
    const auto &          n = points.GetPointData()->ElementAt(it.Index());
    itk::Point<double, 3> q;
    for (int k = 0; k < 3; ++k)
      q[k] = static_cast<double>(it.Value()[k]) + h * static_cast<double>(n[k]);
    itk::Index<3> idx;
    if (mask->TransformPhysicalPointToIndex(q, idx))
      agree += mask->GetPixel(idx) != 0;
    ++total;
  }
  if (inside->GetNumberOfOddRows() > 0 || 4 * agree < 3 * total)
  {
    notes.push_back("closed surface, but its inside does not match the inward normals (" +
                    std::to_string(total > 0 ? (100 * agree) / total : 0) + " % agree): the mask steps are skipped");
    return nullptr;
  }
  const auto s = mask->GetLargestPossibleRegion().GetSize();
  notes.push_back("closed surface: its inside (" + std::to_string(s[0]) + " x " + std::to_string(s[1]) + " x " +
                  std::to_string(s[2]) + " voxels) guides the bridging, tip extension and centering");
  return mask;
}

void
LoadPointCloud(const std::string & path, const CenterlineOptions & o, StepReporter & steps, LoadedInput & in)
{
  steps.Begin("read points");
  PointCloudReadReport report;
  auto                 cloud = ReadPointCloud(path, &report);
  steps.End();
  if (cloud->GetNumberOfPoints() < 3)
  {
    throw InputError(path, "a point cloud needs at least 3 points, got " + std::to_string(cloud->GetNumberOfPoints()));
  }
  in.gridStep = MeanNearestNeighbourDistance(cloud);
  if (report.hasNormals)
  {
    // File normals follow the usual outward convention unless told.
    if (o.orientation != "inward")
    {
      for (auto it = cloud->GetPointData()->Begin(); it != cloud->GetPointData()->End(); ++it)
      {
        it.Value() = -it.Value();
      }
    }
    in.points = cloud;
    in.oriented = !VotesOrientation(o);
    in.givenNormals = true;
    if (o.orientation == "winding")
    {
      in.notes.push_back("a point cloud has no winding: orientation voted per point (as auto)");
    }
  }
  else
  {
    using Estimator = itk::PointCloudNormalEstimationFilter<PointSet, PointSet>;
    auto pca = Estimator::New();
    pca->SetInput(cloud);
    pca->SetUseInputNormals(false);
    // Default: the filter's k = 16 nearest neighbours (measured best on noisy
    // clouds; a radius of 2 x the nearest-neighbour spacing leaves too few
    // points once noise shrinks that spacing: Documentation/Method.md,
    // "Robust normals"). An explicit --normal-smoothing R uses the radius R.
    if (o.normalSmoothing > 0.0)
    {
      pca->SetNeighborhoodRadius(o.normalSmoothing);
    }
    steps.Watch(pca, "PCA normals");
    pca->Update();
    in.points = pca->GetOutput();
    // A grid finer than the surface's noise resolves the noise, not the
    // tube: the PCA normals of a densely sampled noisy cloud scatter over
    // several voxels and the confident voxels fragment (a one-sided branching
    // tube with 0.2 mm noise sampled every 0.15 mm: 17 components at its
    // 0.12 mm spacing, one at 0.4 mm). So the default step is at least four
    // median plane residuals (k = 16 neighbours absorb part of the noise:
    // 0.2 mm of noise gave a residual of 0.115 mm), but no coarser than
    // r_max / 6: on a sparse cloud the residual measures the tube's
    // curvature across the neighbourhood, not noise, and a coarser grid lost
    // accuracy there (F1 0.87 -> 0.79 at 0.4 mm spacing).
    in.gridStep = std::max(in.gridStep, std::min(4.0 * pca->GetMedianPlaneResidual(), o.rmax / 6.0));
    in.oriented = false; // the sign of a PCA normal is arbitrary
    if (o.orientation != "auto")
    {
      in.notes.push_back("normals estimated by PCA have no sign: orientation chosen automatically");
    }
    if (pca->GetNumberOfSkippedPoints() > 0)
    {
      in.notes.push_back("skipped " + std::to_string(pca->GetNumberOfSkippedPoints()) +
                         " points with too few neighbours for a normal");
    }
  }
}

/** Reads the volume in its own pixel type, keeps its grid as in.grid
 * (information only, no pixels) and, as float, only the foreground's
 * bounding box plus one voxel (clipped to the image) as in.volume, with its
 * own origin. Outside that box every voxel is background, which is also what
 * the boundary filter assumes outside its input, so the boundary points are
 * the same; a 512^3 uint8 mask costs its 128 MB instead of 128 MB plus a
 * 512 MB float copy whose background nobody reads. */
template <typename TPixel>
void
ReadForegroundBox(const std::string & path, const CenterlineOptions & o, LoadedInput & in)
{
  using ImageType = itk::Image<TPixel, 3>;
  const auto image = ReadImageFile<ImageType>(path);
  in.grid = FloatImage::New();
  in.grid->CopyInformation(image);
  in.grid->SetRegions(image->GetLargestPossibleRegion()); // never allocated
  auto box = ForegroundBoundingRegion(image.GetPointer(), ForegroundRuleFromOptions(o));
  if (box.GetNumberOfPixels() == 0)
  {
    throw InputError(path, "the foreground is empty: no voxel matches the label or threshold");
  }
  box.PadByRadius(1);
  box.Crop(image->GetLargestPossibleRegion());
  auto roi = itk::RegionOfInterestImageFilter<ImageType, FloatImage>::New();
  roi->SetInput(image);
  roi->SetRegionOfInterest(box);
  roi->Update();
  in.volume = roi->GetOutput();
  in.volume->DisconnectPipeline(); // frees the whole image read
}

void
LoadVolume(const std::string & path, const CenterlineOptions & o, StepReporter & steps, LoadedInput & in)
{
  steps.Begin("read volume");
  if (!fs::exists(path))
  {
    throw InputError(path, "no such file");
  }
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw InputError(path, "not a readable image (unknown format or corrupt header)");
  }
  try
  {
    io->SetFileName(path);
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw InputError(path, std::string("cannot read the image header: ") + e.GetDescription());
  }
  if (io->GetNumberOfDimensions() != 3)
  {
    throw InputError(path, "the image is " + std::to_string(io->GetNumberOfDimensions()) +
                             "-D; a 3-D volume is needed");
  }
  if (io->GetNumberOfComponents() != 1)
  {
    throw InputError(path, "the image has " + std::to_string(io->GetNumberOfComponents()) +
                             " components per voxel; a scalar label or mask image is needed");
  }
  const auto component = io->GetComponentType();
  const bool isFloat = component == itk::IOComponentEnum::FLOAT || component == itk::IOComponentEnum::DOUBLE;
  if (isFloat && std::isnan(o.threshold) && o.label.empty())
  {
    throw UsageError(path + ": a floating-point image needs --threshold X (and --inside below|above)");
  }
  switch (component)
  {
    case itk::IOComponentEnum::UCHAR:
      ReadForegroundBox<uint8_t>(path, o, in);
      break;
    case itk::IOComponentEnum::CHAR:
      ReadForegroundBox<int8_t>(path, o, in);
      break;
    case itk::IOComponentEnum::USHORT:
      ReadForegroundBox<uint16_t>(path, o, in);
      break;
    case itk::IOComponentEnum::SHORT:
      ReadForegroundBox<int16_t>(path, o, in);
      break;
    case itk::IOComponentEnum::UINT:
      ReadForegroundBox<uint32_t>(path, o, in);
      break;
    case itk::IOComponentEnum::INT:
      ReadForegroundBox<int32_t>(path, o, in);
      break;
    default: // float, double and 64-bit integers: as float
      ReadForegroundBox<float>(path, o, in);
      break;
  }
  steps.End();

  using Segmentation = itk::SegmentationToOrientedPointsFilter<FloatImage, PointSet>;
  auto boundary = Segmentation::New();
  boundary->SetInput(in.volume);
  if (!std::isnan(o.threshold))
  {
    boundary->SetForegroundMode(Segmentation::ForegroundModeEnum::Threshold);
    boundary->SetThreshold(o.threshold);
    boundary->SetInsideIsBelow(o.inside == "below");
  }
  else if (!o.label.empty())
  {
    if (o.label == "all")
    {
      throw UsageError("--label all is not supported yet: give one label value");
    }
    double value = 0.0;
    try
    {
      value = std::stod(o.label);
    }
    catch (const std::exception &)
    {
      throw UsageError("--label: expected a number or 'all', got '" + o.label + "'");
    }
    boundary->SetForegroundMode(Segmentation::ForegroundModeEnum::Label);
    boundary->SetLabel(static_cast<float>(value));
  }
  if (o.sigma > 0.0)
  {
    boundary->SetSigma(o.sigma);
  }
  steps.Watch(boundary, "boundary normals");
  boundary->Update();
  in.points = boundary->GetOutput();
  in.oriented = true;

  // The foreground as a mask on the foreground's bounding box plus one voxel
  // of background (tvBranchLabelMap.h): a 512^3 volume with a small object
  // stays small. The graph joins its components along it, and the automatic
  // r_max measures it.
  using Mask = itk::Image<uint8_t, 3>;
  {
    const ForegroundRule rule = ForegroundRuleFromOptions(o);
    auto                 box = ForegroundBoundingRegion(in.volume.GetPointer(), rule);
    if (box.GetNumberOfPixels() == 0)
    {
      throw InputError(path, "the foreground is empty: no voxel matches the label or threshold");
    }
    box.PadByRadius(1);
    in.mask = Mask::New();
    in.mask->CopyInformation(in.volume);
    in.mask->SetRegions(box);
    in.mask->Allocate(true);
    // The padding outside the volume stays 0; inside, one parallel pass.
    auto inside = box;
    inside.Crop(in.volume->GetBufferedRegion());
    itk::MultiThreaderBase::New()->ParallelizeImageRegion<3>(
      inside,
      [&](const itk::ImageRegion<3> & part) {
        itk::ImageRegionConstIterator<FloatImage> vit(in.volume, part);
        itk::ImageRegionIterator<Mask>            mit(in.mask, part);
        for (; !vit.IsAtEnd(); ++vit, ++mit)
        {
          mit.Set(rule.Inside(vit.Get()) ? 1 : 0);
        }
      },
      nullptr);
  }

  // Automatic r_max: the largest inscribed ball of the foreground, x 1.2.
  if (!(o.rmax > 0.0))
  {
    steps.Begin("estimate r_max");
    const auto box = in.mask->GetBufferedRegion();
    const auto mask = in.mask;
    auto distance = itk::SignedMaurerDistanceMapImageFilter<Mask, FloatImage>::New();
    distance->SetInput(mask);
    distance->SetUseImageSpacing(true);
    distance->SetInsideIsPositive(true);
    distance->SetSquaredDistance(true); // one square root, of the maximum
    distance->Update();
    float      largestSquared = 0.0f;
    std::mutex merge;
    itk::MultiThreaderBase::New()->ParallelizeImageRegion<3>(
      box,
      [&](const itk::ImageRegion<3> & part) {
        float partLargest = 0.0f;
        for (itk::ImageRegionConstIterator<FloatImage> dit(distance->GetOutput(), part); !dit.IsAtEnd(); ++dit)
        {
          partLargest = std::max(partLargest, dit.Get());
        }
        std::lock_guard<std::mutex> lock(merge);
        largestSquared = std::max(largestSquared, partLargest);
      },
      nullptr);
    const double largest = std::sqrt(static_cast<double>(largestSquared));
    // The distance is to the centres of the boundary voxels, on average half
    // a voxel inside the surface, and the deepest voxel centre is up to half
    // a voxel off the axis: add one voxel (the largest spacing), else r_max
    // falls a voxel short and, on coarse grids, the rays stop before the axis.
    const auto & spacing = in.volume->GetSpacing();
    in.automaticRadius = 1.2 * (largest + std::max({ spacing[0], spacing[1], spacing[2] }));
    steps.End();
  }
}

/** Copies a cropped map into a zero image of the full input grid. */
template <typename TImage>
typename TImage::Pointer
PasteIntoGrid(const TImage * crop, const FloatImage * grid)
{
  auto full = TImage::New();
  full->CopyInformation(grid);
  full->SetRegions(grid->GetLargestPossibleRegion());
  full->Allocate(true);
  typename TImage::IndexType start;
  grid->TransformPhysicalPointToIndex(crop->GetOrigin(), start);
  typename TImage::RegionType target(start, crop->GetLargestPossibleRegion().GetSize());
  itk::ImageAlgorithm::Copy(crop, full.GetPointer(), crop->GetLargestPossibleRegion(), target);
  return full;
}

/** Resident memory of this process now and its peak so far, bytes (Linux
 * /proc/self/status VmRSS and VmHWM; 0 where unavailable). */
void
ResidentBytes(double & current, double & peak)
{
  current = peak = 0.0;
  std::ifstream status("/proc/self/status");
  std::string   line;
  while (std::getline(status, line))
  {
    double kib = 0.0;
    if (line.rfind("VmRSS:", 0) == 0 && std::istringstream(line.substr(6)) >> kib)
      current = 1024.0 * kib;
    else if (line.rfind("VmHWM:", 0) == 0 && std::istringstream(line.substr(6)) >> kib)
      peak = 1024.0 * kib;
  }
  // Released image buffers kept for reuse are resident but free.
  current = std::max(0.0, current - static_cast<double>(itk::TubeVoteDetail::LazyZeroCache::Instance().GetCachedBytes()));
}

/** Voxels of the graph's dilation ball, as ConfidenceToCenterlineGraphFilter
 * paints them (GetDilationOffsets); for a ball over 64 voxels in radius
 * along an axis, its volume in voxels instead of a count over 129^3
 * offsets or more. */
double
BallVoxels(const double spacing[3], double distance)
{
  VoteFilter::GraphFilterType::SpacingType s;
  for (int k = 0; k < 3; ++k)
  {
    if (!(std::floor(distance / spacing[k]) <= 64.0))
      return 4.0 / 3.0 * itk::Math::pi * distance * distance * distance / (spacing[0] * spacing[1] * spacing[2]);
    s[k] = spacing[k];
  }
  return std::max(1.0, static_cast<double>(VoteFilter::GraphFilterType::GetDilationOffsets(s, distance).size()));
}

/** Peak-memory estimate of the rest of the run, checked against the budget
 * before the vote (issue 6). What is still to come:
 * - the four maps of the full grid (accumulation, votes, confidence, radius:
 *   4 B each), 16 B per grid voxel, alive until the end. The last three are
 *   resident only where rays have their maxima (small lazy pages), mostly a
 *   small part, but all of it for a dense input: counted in full, so that
 *   the estimate stays an upper bound;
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
 * - extraBytes (volumes: one map pasted into the full input grid at a time,
 *   for the maps asked for in formats other than NRRD).
 * Added to the resident size now; the peak so far is a lower bound. Throws
 * UsageError naming the bytes needed and the budget. Returns the estimate. */
double
CheckMemoryBudget(const double grid[3], const double crop[3], double ballVoxels, double rmax,
                  std::size_t numberOfPoints, double extraBytes, double budget, double step)
{
  constexpr double MapBytesPerVoxel = 16.0;
  constexpr double GraphBytesPerSetVoxel = 64.0;
  constexpr double BytesPerPoint = 96.0;
  const double     voxels = grid[0] * grid[1] * grid[2];
  const double     cropVoxels = std::min(voxels, crop[0] * crop[1] * crop[2]);
  const double     points = static_cast<double>(numberOfPoints);
  const double     centreVoxels = std::min(points, 4.0 * points * step / (itk::Math::pi * rmax));
  const double     setVoxels = std::min(cropVoxels, ballVoxels * centreVoxels);
  double           current = 0.0, peakSoFar = 0.0;
  ResidentBytes(current, peakSoFar);
  const double needed = std::max(peakSoFar, current + MapBytesPerVoxel * voxels + GraphBytesPerSetVoxel * setVoxels +
                                              BytesPerPoint * static_cast<double>(numberOfPoints) + extraBytes);
  if (!(needed <= budget))
  {
    auto bytes = [](double b) {
      std::ostringstream t;
      if (b < 1e18)
        t << std::fixed << std::setprecision(0) << b;
      else
        t << std::setprecision(3) << b;
      return t.str();
    };
    std::ostringstream s;
    s << std::setprecision(4) << "not enough memory: the run needs an estimated " << bytes(needed) << " bytes ("
      << needed / (1024.0 * 1024.0 * 1024.0) << " GiB; grid " << grid[0] << " x " << grid[1] << " x " << grid[2]
      << " voxels at " << step << " mm), over the memory budget of " << bytes(budget) << " bytes ("
      << budget / (1024.0 * 1024.0 * 1024.0)
      << " GiB, --max-memory): use a coarser --grid-step, a smaller --rmax or a larger --max-memory";
    throw UsageError(s.str());
  }
  return needed;
}

/** Output files, grouped per folder, each folder one OutputTransaction. */
class Outputs
{
public:
  explicit Outputs(std::string directory)
    : m_Directory(std::move(directory))
  {}
  /** Temporary path for `name` in the output folder, or for an explicit
   * path when `explicitPath` is set. */
  std::string
  Path(const std::string & name, const std::string & explicitPath = std::string())
  {
    const fs::path target = explicitPath.empty() ? fs::path(m_Directory) / name : fs::path(explicitPath);
    const std::string folder = target.parent_path().empty() ? "." : target.parent_path().string();
    auto &            tx = m_Transactions[folder];
    if (!tx)
    {
      tx = std::make_unique<OutputTransaction>(folder);
    }
    const std::string tmp = tx->TemporaryPath(target.filename().string());
    RegisterTemporaryFile(tmp);
    m_Final.push_back(tx->FinalPath(target.filename().string()));
    return tmp;
  }
  void
  Commit()
  {
    for (auto & entry : m_Transactions)
    {
      entry.second->Commit();
    }
    ClearTemporaryFiles();
  }
  const std::vector<std::string> &
  GetFinalPaths() const
  {
    return m_Final;
  }

private:
  std::string                                               m_Directory;
  std::map<std::string, std::unique_ptr<OutputTransaction>> m_Transactions;
  std::vector<std::string>                                  m_Final;
};

ProgressStyle
ChooseStyle(const CenterlineOptions & o)
{
  if (o.slicerProgress || !o.returnParameterFile.empty() || !o.processInformationAddress.empty())
  {
    return ProgressStyle::Slicer;
  }
  if (o.quiet)
  {
    return ProgressStyle::Quiet;
  }
  return isatty(STDERR_FILENO) ? ProgressStyle::Bar : ProgressStyle::Lines;
}
} // namespace

void
AddCenterlineOptions(CLI::App & c, CenterlineOptions & o)
{
  c.add_option("input", o.input, "Input mesh (.off .ply .stl .obj .vtk .vtp), point cloud (.ply .xyz .txt .pts) or "
                                 "segmented volume (.nrrd .nhdr .nii .nii.gz .mha .mhd)");
  c.add_option("--input-volume,--inputVolume", o.inputVolume, "Input segmented volume (as INPUT; used by 3D Slicer)");
  c.add_option("--input-model,--inputModel", o.inputModel, "Input surface model (as INPUT; used by 3D Slicer)");
  c.add_option("--rmax", o.rmax, "Largest tube radius r_max, mm (required for meshes and point clouds; "
                                 "volumes: default 1.2 x largest inscribed ball)");
  c.add_option("--output-dir,--outputDir,-o", o.outputDir, "Output folder (default: ./<input stem>_tubevote)");
  c.add_option("--grid-step", o.gridStep, "Grid step, mm (default: mean edge length of a mesh, mean "
                                          "nearest-neighbour spacing of a cloud, coarser on a noisy cloud without normals; volumes use "
                                          "their own grid)");
  c.add_option("--confidence-threshold,--confidenceThreshold", o.confidenceThreshold, "Centerline voxels have confidence >= T, in [0, 1] (default 0.5)")
    ->check(CLI::Range(0.0, 1.0));
  c.add_option("--min-accumulation", o.minimumAccumulation, "Confidence is 0 where fewer rays cross a voxel (default 3)");
  c.add_option("--orientation", o.orientation, "Normal orientation: auto (vote per face or point), winding (meshes: "
                                               "one vote per consistently wound patch), outward (faces counter-"
                                               "clockwise seen from outside; cloud normals point out) or inward "
                                               "(default auto)")
    ->check(CLI::IsMember({ "auto", "winding", "outward", "inward" }));
  c.add_option("--sample-spacing", o.sampleSpacing, "Meshes: largest distance between the rays cast from one face, mm; "
                                                    "larger faces are subdivided (default: 2 x grid step when --grid-step "
                                                    "is finer than the mean edge, else 0: one ray per face)");
  c.add_option("--normal-smoothing", o.normalSmoothing, "Normal smoothing radius, mm (default: the larger of 2 x grid step and r_max / 10; 0 disables)");
  c.add_option("--dilation", o.dilation, "Dilation of the centerline voxels before the geodesic graph, mm (default 2 x grid step)");
  c.add_option("--geodesic-interval", o.geodesicInterval, "Geodesic interval between graph vertices, mm (default 3 x grid step)");
  c.add_option("--start-rule", o.startRule, "Start voxel of each component: accumulation (largest) or radius (largest) "
                                            "(default accumulation)")
    ->check(CLI::IsMember({ "accumulation", "radius" }));
  c.add_flag("--no-cleanup", o.noCleanup, "Keep the raw geodesic graph (no spur pruning, merging, bridging along the mask or the tube, smoothing)");
  c.add_flag("--no-refine", o.noRefine, "Keep the vertices at the centroids of their confident voxels (no move across the "
                                        "branch to the rays' least-squares centre, finer than the grid)");
  c.add_option("--spur-length", o.spurFactor, "Prune terminal branches shorter than this many radii (default 2)");
  c.add_option("--bridge-gap", o.gapFactor, "Bridge gaps up to this many radii between fragment ends (default 4)");
  c.add_option("--bridge-angle", o.gapAngle, "Largest angle of a bridge to its endpoint's direction, degrees (default 45)");
  c.add_option("--min-length", o.minLength, "Drop graph components shorter than this, mm (default 0: keep all)");
  c.add_option("--reference-axis", o.referenceAxis, "Axis X,Y,Z of the angle column of branches.csv (default 0,0,1: z)");
  c.add_option("--label", o.label, "Volumes: foreground is this label value (default: every non-zero voxel)");
  c.add_option("--threshold", o.threshold, "Volumes: foreground by threshold on the voxel value (level sets, float images)");
  c.add_option("--inside", o.inside, "With --threshold: inside is below or above the threshold (default below)")
    ->check(CLI::IsMember({ "below", "above" }));
  c.add_option("--sigma", o.sigma, "Volumes: Gaussian sigma of the gradient normals, mm (default one voxel diagonal)");
  c.add_option("--threads", o.threads, "Number of threads (default: all cores)");
  c.add_option("--max-memory", o.maxMemory, "Memory budget, e.g. 8G or 512M (default 3/4 of physical memory)");
  c.add_flag("--quiet,-q", o.quiet, "No progress and no summary");
  c.add_flag("--no-maps", o.noMaps, "Skip accumulation/confidence/radius.nrrd in the output folder (--output-<map> still "
                                    "writes them): on a fine grid over a large object they are most of the run");
  c.add_option("--output-curve,--outputCurve", o.outputCurve, "Also write the branches as Slicer markups to this .mrk.json");
  c.add_option("--output-model,--outputModel", o.outputModel, "Also write the centerline polylines to this .vtp");
  c.add_option("--output-accumulation,--outputAccumulation", o.outputAccumulation, "Also write the accumulation map to this image file");
  c.add_option("--output-confidence,--outputConfidence", o.outputConfidence, "Also write the confidence map to this image file");
  c.add_option("--output-radius,--outputRadius", o.outputRadius, "Also write the radius map to this image file");
  c.add_option("--labelmap-out,--labelmapOut", o.labelmapOut, "Volumes: also write the branch label map (each foreground "
                                                              "voxel: 1 + id of its nearest branch) to this image file");
  c.add_option("--returnparameterfile", o.returnParameterFile, "Slicer: write the return values to this file");
  c.add_option("--processinformationaddress", o.processInformationAddress, "Slicer: process information (unused)");
  c.add_flag("--slicer-progress", o.slicerProgress, "Print progress as Slicer Execution Model XML on stdout");
  c.add_option("--png", o.png, "Also write a picture (input surface + centerline tubes coloured by radius) to this "
                               ".png (as `tubevote render`; starts Xvfb when there is no display)");
  c.add_option("--png-view", o.pngView, "View of --png: auto, +x, -x, +y, -y, +z, -z or iso (default auto)")
    ->check(CLI::IsMember({ "auto", "+x", "-x", "+y", "-y", "+z", "-z", "iso" }));
  c.add_option("--png-size", o.pngSize, "Size of --png, WIDTHxHEIGHT pixels (default: 1200 high, as wide as the shape needs)");
}

int
RunCenterline(const CenterlineOptions & o)
{
  // Every large image of the run (the reader's, the filters' working and
  // output images, the maps pasted for non-NRRD outputs) gets lazily mapped
  // zero pages: no serial memset of Allocate(true), and the first-touch
  // faults are spread over the threads that write, 2 MiB at a time.
  const itk::ScopedLazyZeroImageContainers lazyZeroImages;
  if (o.label == "all")
  {
    return RunCenterlineAllLabels(o); // tvLabels.cxx: one run per label, merged
  }
  const auto referenceAxis = ParseReferenceAxis(o.referenceAxis);
  std::string input = o.input;
  for (const std::string * alt : { &o.inputVolume, &o.inputModel })
  {
    if (!alt->empty())
    {
      if (!input.empty())
      {
        throw UsageError("give one input: INPUT, --input-volume or --input-model");
      }
      input = *alt;
    }
  }
  if (input.empty())
  {
    throw UsageError("no input file: tubevote centerline INPUT --rmax R (see --help)");
  }
  if (!fs::exists(input))
  {
    throw InputError(input, "no such file");
  }
  if (fs::is_directory(input))
  {
    throw InputError(input, "is a folder, not a file");
  }
  if (o.rmax < 0.0 || !std::isfinite(o.rmax))
  {
    throw UsageError("--rmax must be a positive radius in mm, got " + std::to_string(o.rmax));
  }
  if (o.gridStep < 0.0 || !std::isfinite(o.gridStep))
  {
    throw UsageError("--grid-step must be positive, got " + std::to_string(o.gridStep));
  }
  if (!std::isfinite(o.sampleSpacing))
  {
    throw UsageError("--sample-spacing must be a distance in mm (0: one ray per face), got " +
                     std::to_string(o.sampleSpacing));
  }
  RenderOptions picture;
  if (!o.png.empty())
  {
    // Before the work: a bad size or no OpenGL at all fails at once.
    try
    {
      if (!o.pngSize.empty())
        ParseRenderSize(o.pngSize, picture);
      else
        picture.fitWidth = true;
    }
    catch (const std::invalid_argument & e)
    {
      throw UsageError(e.what());
    }
    picture.view = o.pngView;
    RequireOpenGL();
  }
  const double budget = o.maxMemory.empty() ? DefaultMemoryBudget() : ParseBytes(o.maxMemory);
  if (o.threads > 0)
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(o.threads);
    itk::MultiThreaderBase::SetGlobalMaximumNumberOfThreads(o.threads);
  }

  const InputKind kind = ClassifyInput(input);
  if (kind != InputKind::Volume && !o.labelmapOut.empty())
  {
    throw UsageError("--labelmap-out needs a segmented volume input");
  }
  if (kind != InputKind::Volume && !(o.rmax > 0.0))
  {
    throw UsageError("--rmax R (the largest tube radius, mm) is required for meshes and point clouds");
  }
  std::string outputDir = o.outputDir;
  if (outputDir.empty() && ChooseStyle(o) == ProgressStyle::Slicer)
  {
    // Under Slicer the explicit output paths matter; the rest goes aside.
    outputDir = (fs::temp_directory_path() / ("tubevote-" + std::to_string(::getpid()))).string();
  }
  if (outputDir.empty())
  {
    std::string stem = fs::path(input).filename().string();
    for (const char * ext : { ".nii.gz", ".mrk.json" })
    {
      if (EndsWith(Lower(stem), ext))
      {
        stem = stem.substr(0, stem.size() - std::string(ext).size());
      }
    }
    stem = fs::path(stem).stem().string();
    outputDir = stem + "_tubevote";
  }

  const ProgressStyle style = ChooseStyle(o);
  // Steps shown: reading and normals, orientation, smoothing, the vote, writing.
  std::size_t numberOfSteps = (o.noCleanup ? 3 : 4) + (o.noRefine ? 0 : 1) + 1 + 2;
  if (kind == InputKind::Volume)
    numberOfSteps += o.rmax > 0.0 ? 0 : 1;
  else
    numberOfSteps += (VotesOrientation(o) || kind == InputKind::PointCloud ? 2 : 0) + 1;
  StepReporter steps(style, numberOfSteps);
  LoadedInput         in;
  in.kind = kind;
  if (kind == InputKind::Mesh)
    LoadMesh(input, o, budget, steps, in);
  else if (kind == InputKind::PointCloud)
    LoadPointCloud(input, o, steps, in);
  else
    LoadVolume(input, o, steps, in);

  const double rmax = o.rmax > 0.0 ? o.rmax : in.automaticRadius;
  if (!(rmax > 0.0))
  {
    throw InputError(input, "cannot estimate r_max: the foreground has no interior");
  }
  const double h = kind == InputKind::Volume
                     ? std::max({ in.volume->GetSpacing()[0], in.volume->GetSpacing()[1], in.volume->GetSpacing()[2] })
                     : (o.gridStep > 0.0 ? o.gridStep : in.gridStep);
  if (!(h > 0.0) || !std::isfinite(h))
  {
    throw InputError(input, "cannot derive a grid step (all points coincide?)");
  }
  if (rmax > 1e4 * h)
  {
    throw UsageError("--rmax " + std::to_string(rmax) + " mm is absurd for a grid step of " + std::to_string(h) +
                     " mm (over 10000 voxels): check the units");
  }

  // Memory budget, meshes and clouds: the accumulation grid of the points'
  // box (as NormalAccumulationImageFilter derives it) and the graph crop.
  const double dilationDistance = o.dilation > 0.0 ? o.dilation : 2.0 * h;
  double       estimatedPeak = 0.0;
  if (kind != InputKind::Volume)
  {
    double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
    for (auto it = in.points->GetPoints()->Begin(); it != in.points->GetPoints()->End(); ++it)
    {
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], static_cast<double>(it.Value()[k]));
        hi[k] = std::max(hi[k], static_cast<double>(it.Value()[k]));
      }
    }
    double grid[3], crop[3];
    for (int k = 0; k < 3; ++k)
    {
      grid[k] = std::ceil((hi[k] - lo[k] + 2.0 * (1.2 * rmax + h)) / h) + 1.0;
      crop[k] = std::ceil((hi[k] - lo[k] + 2.0 * (dilationDistance + h)) / h) + 1.0;
    }
    const double spacing[3] = { h, h, h };
    estimatedPeak = CheckMemoryBudget(grid, crop, BallVoxels(spacing, dilationDistance), rmax,
                                      in.points->GetNumberOfPoints(), 0.0, budget, h);
  }

  // Automatic orientation: bidirectional accumulation, then the vote.
  PointSet::Pointer points = in.points;
  if (!in.oriented)
  {
    using Accumulation = itk::NormalAccumulationImageFilter<PointSet>;
    auto both = Accumulation::New();
    both->SetInput(points);
    both->SetMaximumRadius(rmax);
    Accumulation::SpacingType spacing;
    spacing.Fill(h);
    both->SetSpacing(spacing);
    both->SetBidirectional(true);
    both->SetMaximumNumberOfBytes(budget / 4.0);
    steps.Watch(both, "orientation rays");
    auto vote = itk::NormalOrientationVoteFilter<PointSet>::New();
    vote->SetInput(points);
    vote->SetAccumulationImage(both->GetOutput());
    vote->SetMaximumRadius(rmax);
    vote->SetPatchIds(in.patches); // empty unless --orientation winding: every point decides alone
    steps.Watch(vote, "orientation vote");
    vote->Update();
    points = vote->GetOutput();
    points->DisconnectPipeline();
  }
  // Normal smoothing (meshes and clouds with given normals).
  // Default radius: 2 grid steps, but at least r_max / 10. On a fine mesh of
  // a noisy scan (sectionS0.1: 0.21 mm edges, r_max 8 mm) 2 edges are too
  // few, and the rays from the bumps converge into short sub-surface pieces
  // that break the axis; a tenth of the largest radius smooths the bumps
  // without rounding off the tube (Validation.md, case 3).
  const double smoothing = o.normalSmoothing >= 0.0 ? o.normalSmoothing : std::max(2.0 * h, 0.1 * rmax);
  if (smoothing > 0.0 && (kind == InputKind::Mesh || (kind == InputKind::PointCloud && in.givenNormals)))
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

  // The vote.
  auto vote = VoteFilter::New();
  vote->SetInput(points);
  vote->SetMaximumRadius(rmax);
  auto * accumulation = vote->GetAccumulationFilter();
  accumulation->SetMaximumNumberOfBytes(budget / 4.0);
  if (kind == InputKind::Volume)
  {
    // The image's own grid, cropped to the points plus the ray length.
    const double dacc = accumulation->GetEffectiveAccumulationDistance();
    const auto   region = in.grid->GetLargestPossibleRegion();
    itk::Index<3> lo, hi;
    lo.Fill(itk::NumericTraits<itk::IndexValueType>::max());
    hi.Fill(itk::NumericTraits<itk::IndexValueType>::NonpositiveMin());
    for (auto it = points->GetPoints()->Begin(); it != points->GetPoints()->End(); ++it)
    {
      itk::Point<double, 3> p;
      for (int k = 0; k < 3; ++k)
        p[k] = it.Value()[k];
      itk::Index<3> idx;
      in.grid->TransformPhysicalPointToIndex(p, idx);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], idx[k]);
        hi[k] = std::max(hi[k], idx[k]);
      }
    }
    itk::ImageRegion<3> crop;
    for (int k = 0; k < 3; ++k)
    {
      const auto margin = static_cast<itk::IndexValueType>(std::ceil(dacc / in.grid->GetSpacing()[k])) + 1;
      const auto first = std::max(lo[k] - margin, region.GetIndex()[k]);
      const auto last = std::min(hi[k] + margin, region.GetIndex()[k] + static_cast<itk::IndexValueType>(region.GetSize()[k]) - 1);
      crop.SetIndex(k, first);
      crop.SetSize(k, static_cast<itk::SizeValueType>(std::max<itk::IndexValueType>(last - first + 1, 1)));
    }
    itk::Point<double, 3> origin;
    in.grid->TransformIndexToPhysicalPoint(crop.GetIndex(), origin);
    accumulation->SetSpacing(in.grid->GetSpacing());
    accumulation->SetDirection(in.grid->GetDirection());
    accumulation->SetOrigin(origin);
    accumulation->SetSize(crop.GetSize());
    double grid[3], graphCrop[3];
    for (int k = 0; k < 3; ++k)
    {
      grid[k] = static_cast<double>(crop.GetSize()[k]);
      graphCrop[k] = std::min(grid[k], static_cast<double>(hi[k] - lo[k] + 1) +
                                         2.0 * (std::ceil(dilationDistance / in.grid->GetSpacing()[k]) + 1.0));
    }
    // A map asked for in a format other than NRRD is pasted into a zero
    // image of the whole input grid first (WriteNrrdOnGrid needs none).
    bool pasted = false;
    for (const std::string * path : { &o.outputAccumulation, &o.outputConfidence, &o.outputRadius, &o.labelmapOut })
    {
      pasted = pasted || (!path->empty() && !tubevote::IsNrrdPath(*path));
    }
    const double spacing[3] = { in.grid->GetSpacing()[0], in.grid->GetSpacing()[1], in.grid->GetSpacing()[2] };
    estimatedPeak = CheckMemoryBudget(grid, graphCrop, BallVoxels(spacing, dilationDistance), rmax,
                                      points->GetNumberOfPoints(),
                      pasted ? 4.0 * static_cast<double>(region.GetNumberOfPixels()) : 0.0, budget, h);
  }
  else
  {
    VoteFilter::AccumulationFilterType::SpacingType spacing;
    spacing.Fill(h);
    accumulation->SetSpacing(spacing);
  }
  vote->GetConfidenceFilter()->SetMinimumAccumulation(o.minimumAccumulation);
  auto * graph = vote->GetGraphFilter();
  graph->SetConfidenceThreshold(o.confidenceThreshold);
  graph->SetDilationDistance(o.dilation);
  graph->SetGeodesicInterval(o.geodesicInterval);
  graph->SetStartRule(o.startRule == "radius" ? VoteFilter::GraphFilterType::StartRuleEnum::MaximumRadius
                                              : VoteFilter::GraphFilterType::StartRuleEnum::MaximumAccumulation);
  vote->SetCleanup(!o.noCleanup);
  if (kind == InputKind::Volume && !o.noCleanup)
  {
    // Components that the segmentation connects are joined inside it.
    vote->SetForegroundMask(in.mask);
  }
  if (kind == InputKind::Mesh && !o.noCleanup)
  {
    // A closed surface bounds an inside, which then plays the segmentation's
    // part in the mask steps (Validation.md, "Vessel and airway trees").
    in.mask = MeshInsideMask(*in.mesh, *points, h, budget - estimatedPeak, in.notes);
    if (in.mask)
    {
      estimatedPeak += static_cast<double>(in.mask->GetLargestPossibleRegion().GetNumberOfPixels());
      vote->SetForegroundMask(in.mask);
    }
  }
  auto * cleanup = vote->GetCleanupFilter();
  cleanup->SetSpurLengthFactor(o.spurFactor);
  cleanup->SetMaximumGapFactor(o.gapFactor);
  cleanup->SetMaximumGapAngle(o.gapAngle);
  cleanup->SetMinimumComponentLength(o.minLength);
  steps.Watch(accumulation, "accumulation");
  steps.Watch(vote->GetConfidenceFilter(), "confidence");
  steps.Watch(graph, "geodesic graph");
  steps.Watch(cleanup, "clean-up");
  vote->SetRefinement(!o.noRefine);
  auto * refinement = vote->GetRefinementFilter();
  if (!o.noRefine)
    steps.Watch(refinement, "refinement");

  Outputs out(outputDir);
  // Maps of a volume lie on the input grid, so that they overlay it. They
  // were computed on the foreground box: a NRRD is written on the grid
  // straight from the box (WriteNrrdOnGrid, which also gzips the slices in
  // parallel); other formats go through a zero image of the whole grid and
  // ITK's writer. Meshes: the map's own grid.
  // `nonzero`: where the map can be nonzero, if known (the voted region).
  auto writeMap = [&](auto * image, const std::string & path, const itk::ImageRegion<3> * nonzero = nullptr) {
    using ImageType = std::remove_const_t<std::remove_pointer_t<decltype(image)>>;
    const itk::ImageBase<3> * grid = kind == InputKind::Volume ? static_cast<const itk::ImageBase<3> *>(in.grid.GetPointer())
                                                               : static_cast<const itk::ImageBase<3> *>(image);
    if (tubevote::IsNrrdPath(path))
    {
      tubevote::WriteNrrdOnGrid(image, grid, path, nonzero);
      return;
    }
    typename ImageType::Pointer full;
    if (kind == InputKind::Volume)
    {
      full = PasteIntoGrid<ImageType>(image, in.grid);
    }
    else
    {
      // A view of the pixels without the vote's pipeline (the writer would
      // otherwise update it).
      full = ImageType::New();
      full->Graft(image);
    }
    tubevote::WriteImageFile(full.GetPointer(), path);
  };
  // The three maps are final once the confidence filter has run, and only
  // read after it: they are written on their own thread while the graph is
  // extracted, cleaned and refined, so the run takes the longer of the two
  // and not their sum (Performance.md). The paths are taken here, on the
  // main thread; the task only writes. Were the graph to fail, the future's
  // destructor waits for the task before `out` removes the temporary files.
  std::future<void> mapsTask;
  vote->GetConfidenceFilter()->AddObserver(itk::EndEvent(), [&](const itk::EventObject &) {
    const auto * accumulationMap = vote->GetAccumulationFilter()->GetOutput();
    const auto * confidenceMap = vote->GetConfidenceFilter()->GetConfidenceOutput();
    const auto * radiusMap = vote->GetConfidenceFilter()->GetRadiusOutput();
    // Each map in the output folder (unless --no-maps), and again where
    // --output-<map> asks.
    auto pathsOf = [&](const char * name, const std::string & explicitPath) {
      std::vector<std::string> paths;
      if (!o.noMaps)
        paths.push_back(out.Path(name));
      if (!explicitPath.empty())
        paths.push_back(out.Path("", explicitPath));
      return paths;
    };
    const auto accumulationPaths = pathsOf("accumulation.nrrd", o.outputAccumulation);
    const auto confidencePaths = pathsOf("confidence.nrrd", o.outputConfidence);
    const auto radiusPaths = pathsOf("radius.nrrd", o.outputRadius);
    // The confidence and radius are zero outside the voted region: only it
    // is read (their other lazily mapped pages are never faulted in).
    const itk::ImageRegion<3> voted = vote->GetConfidenceFilter()->GetVotedRegion();
    mapsTask = std::async(std::launch::async, [=, &writeMap]() {
      auto writeAll = [&writeMap](auto * image, const std::vector<std::string> & paths,
                                  const itk::ImageRegion<3> * nonzero) {
        for (const auto & path : paths)
          writeMap(image, path, nonzero);
      };
      writeAll(accumulationMap, accumulationPaths, nullptr);
      writeAll(confidenceMap, confidencePaths, &voted);
      writeAll(radiusMap, radiusPaths, &voted);
    });
  });
  vote->Update();

  // Outputs.
  steps.Begin("write outputs");
  const itk::CenterlineGraph * result = vote->GetOutput();
  // --label L: every vertex carries L (the Label of the outputs; issue 8).
  itk::CenterlineGraph::Pointer tagged;
  if (kind == InputKind::Volume && !o.label.empty() && std::isnan(o.threshold))
  {
    tagged = TagGraphLabel(*result, static_cast<int>(std::lround(std::stod(o.label))));
    result = tagged;
  }
  GraphFileMetadata            meta;
  meta.units = "mm";
  meta.coordinateSystem = "LPS";
  meta.numericParameters = { { "rmax", rmax },
                             { "accumulationDistance", accumulation->GetEffectiveAccumulationDistance() },
                             { "gridStep", h },
                             { "confidenceThreshold", o.confidenceThreshold },
                             { "minimumAccumulation", static_cast<double>(o.minimumAccumulation) },
                             { "normalSmoothing", (kind == InputKind::Mesh || in.givenNormals) ? smoothing : 0.0 },
                             { "sampleSpacing", in.sampleSpacing },
                             { "dilation", graph->GetEffectiveDilationDistance() },
                             { "geodesicInterval", graph->GetEffectiveGeodesicInterval() } };
  meta.textParameters = { { "input", fs::path(input).filename().string() },
                          { "orientation", o.orientation },
                          { "startRule", o.startRule },
                          { "cleanup", o.noCleanup ? "off" : "on" },
                          { "refinement", o.noRefine ? "off" : "on" } };
  for (unsigned int k = 0; k < 3; ++k)
    meta.referenceAxis[k] = referenceAxis[k];
  meta.extraction = {
    { "centerlineVoxels", static_cast<double>(graph->GetNumberOfCenterlineVoxels()) },
    { "minimumComponentSize", static_cast<double>(graph->GetMinimumComponentSize()) },
    { "maximumNumberOfComponents", static_cast<double>(graph->GetMaximumNumberOfComponents()) },
    { "componentsExtracted", static_cast<double>(graph->GetNumberOfComponents()) },
    { "componentsDroppedBySize", static_cast<double>(graph->GetNumberOfDroppedComponents()) },
    { "minimumComponentLength", o.noCleanup ? 0.0 : o.minLength },
    { "componentsDroppedByLength", o.noCleanup ? 0.0 : static_cast<double>(cleanup->GetNumberOfDroppedComponents()) },
    { "gapsBridged", o.noCleanup ? 0.0 : static_cast<double>(cleanup->GetNumberOfBridges()) },
    { "foregroundBridges", vote->GetForegroundMask() ? static_cast<double>(vote->GetForegroundBridgingFilter()->GetNumberOfBridges()) : 0.0 },
    { "outputComponents", static_cast<double>(result->GetNumberOfComponents()) }
  };
  // The VTK files (thickness.vtp, then the graph's VTP) are written on
  // their own thread (VTK's compressors are serial, and all VTK calls stay
  // on that one thread) while the maps are compressed on ITK's pool and the
  // text files are written here: the step takes the longest of the three,
  // not their sum. The task only reads the run's results; the paths are
  // taken here, on the main thread.
  const auto &      maxima = vote->GetRayMaxima();
  const std::string thicknessPath = out.Path("thickness.vtp");
  std::vector<std::string> graphVTPPaths{ out.Path("centerline.vtp") };
  if (!o.outputModel.empty())
    graphVTPPaths.push_back(out.Path("", o.outputModel));
  auto              vtkTask = std::async(std::launch::async, [&]() {
      if (kind == InputKind::Mesh)
      {
        // A face's thickness: the area-weighted mean over its rays that found a
        // maximum (one ray, unless the face was subdivided).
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
        WriteThicknessVTP(*in.mesh, thickness, thicknessPath);
      }
      else
      {
        std::vector<float> thickness(maxima.size(), std::numeric_limits<float>::quiet_NaN());
        for (std::size_t i = 0; i < maxima.size(); ++i)
        {
          if (maxima[i].Offset >= 0)
            thickness[i] = maxima[i].Distance;
        }
        WriteThicknessVTP(*points, thickness, thicknessPath);
      }
      for (const auto & path : graphVTPPaths)
        WriteCenterlineGraphVTP(*result, path);
  });
  WriteCenterlineGraphJSON(*result, out.Path("centerline.json"), meta);
  WriteCenterlineGraphMarkups(*result, out.Path("centerline.mrk.json"), "LPS");
  WriteCenterlineGraphSWC(*result, out.Path("centerline.swc"));
  WriteBranchTableCSV(itk::MeasureBranches(result, referenceAxis), out.Path("branches.csv"));
  WriteComponentTableCSV(itk::SummarizeComponents(result), out.Path("components.csv"));
  if (!o.outputCurve.empty())
    WriteCenterlineGraphMarkups(*result, out.Path("", o.outputCurve), "LPS");

  if (!o.labelmapOut.empty()) // volumes only (checked with the options)
  {
    // Each foreground voxel: 1 + its nearest branch (tvBranchLabelMap.h).
    const auto labels = MakeBranchLabelMap(in.volume, ForegroundRuleFromOptions(o), *result);
    writeMap(labels.GetPointer(), out.Path("", o.labelmapOut));
  }
  vtkTask.get(); // rethrow the tasks' errors, if any
  if (!mapsTask.valid())
    throw std::logic_error("the maps were not written: the confidence filter did not run");
  mapsTask.get();

  // Summary numbers.
  const auto   branches = itk::MeasureBranches(result);
  const double totalLength = result->GetTotalLength();
  double       rmin = std::numeric_limits<double>::infinity(), rlargest = 0.0;
  for (const auto & v : result->GetVertices())
  {
    rmin = std::min(rmin, v.Radius);
    rlargest = std::max(rlargest, v.Radius);
  }
  if (result->GetNumberOfVertices() == 0)
    rmin = 0.0;
  if (!o.returnParameterFile.empty())
  {
    std::ofstream ret(out.Path("", o.returnParameterFile));
    ret << "vertexCount = " << result->GetNumberOfVertices() << "\n";
    ret << "branchCount = " << branches.size() << "\n";
    ret << "totalLength = " << totalLength << "\n";
    ret << "rmaxUsed = " << rmax << "\n";
    if (!ret)
      throw InputError(o.returnParameterFile, "cannot write the return parameters");
  }
  if (!o.png.empty())
  {
    std::ostringstream title;
    title << fs::path(input).filename().string() << ": " << branches.size() << " branches, "
          << result->GetJunctions().size() << " junctions, " << std::fixed << std::setprecision(0) << totalLength
          << " mm";
    picture.title = title.str();
    RenderRunPicture(in.mesh.GetPointer(), in.volume.GetPointer(),
                     VolumeSurfaceOptions{ o.label, o.threshold, o.inside == "below" },
                     kind == InputKind::PointCloud ? points.GetPointer() : nullptr, *result, picture,
                     out.Path("", o.png));
  }
  PauseForTesting("commit");
  out.Commit();
  steps.End();

  if (style != ProgressStyle::Quiet && style != ProgressStyle::Slicer)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(3);
    s << "TubeVote centerline of " << input << "\n";
    for (const auto & note : in.notes)
      s << "  note: " << note << "\n";
    s << "  points:      " << points->GetNumberOfPoints() << " (grid step " << h << " mm, r_max " << rmax
      << " mm" << (o.rmax > 0.0 ? "" : ", estimated") << ")\n";
    const auto size = vote->GetAccumulationOutput()->GetLargestPossibleRegion().GetSize();
    s << "  grid:        " << size[0] << " x " << size[1] << " x " << size[2] << " voxels, "
      << graph->GetNumberOfCenterlineVoxels() << " centerline voxels\n";
    s << "  graph:       " << result->GetNumberOfVertices() << " vertices, " << result->GetNumberOfEdges()
      << " edges, " << branches.size() << " branches, " << result->GetJunctions().size() << " junctions, "
      << result->GetEndpoints().size() << " endpoints, " << result->GetNumberOfComponents() << " components, "
      << result->GetNumberOfCycles() << " cycles\n";
    s << "  length:      " << totalLength << " mm\n";
    s << "  memory:      estimated peak " << std::setprecision(0) << estimatedPeak << " bytes, budget " << budget
      << " bytes\n"
      << std::setprecision(3);
    s << "  radius:      " << rmin << " .. " << rlargest << " mm\n";
    if (!o.noCleanup)
    {
      s << "  clean-up:    " << cleanup->GetNumberOfPrunedBranches() << " spurs pruned, "
        << cleanup->GetNumberOfMergedJunctions() << " junctions merged, " << cleanup->GetNumberOfBridges()
        << " gaps bridged, " << cleanup->GetNumberOfDroppedComponents() << " short components dropped\n";
      if (vote->GetForegroundMask())
      {
        s << "  foreground:  " << vote->GetForegroundBridgingFilter()->GetNumberOfBridges()
          << " components joined along the mask\n";
      }
    }
    if (!o.noRefine)
    {
      s << "  refinement:  " << refinement->GetNumberOfMovedVertices() << " vertices moved across their branch, median "
        << refinement->GetMedianDisplacement() << " mm\n";
    }
    if (graph->GetNumberOfDroppedComponents() > 0)
    {
      s << "  dropped:     " << graph->GetNumberOfDroppedComponents()
        << " tiny clusters of centerline voxels (below the minimum component size)\n";
    }
    s << "  components:  " << result->GetNumberOfComponents() << " out; extracted " << graph->GetNumberOfComponents()
      << ", dropped " << graph->GetNumberOfDroppedComponents() << " below " << graph->GetMinimumComponentSize()
      << " centerline voxels"
      << (graph->GetMaximumNumberOfComponents() > 0
            ? " or beyond the " + std::to_string(graph->GetMaximumNumberOfComponents()) + " largest"
            : std::string())
      << ", " << (o.noCleanup ? 0 : cleanup->GetNumberOfDroppedComponents()) << " shorter than " << o.minLength
      << " mm (--min-length)\n";
    s << "  time:       ";
    double total = 0.0;
    for (const auto & t : steps.GetTimes())
    {
      s << " " << t.first << " " << std::setprecision(2) << t.second << " s;";
      total += t.second;
    }
    s << " total " << total << " s\n";
    s << "  outputs in " << fs::absolute(outputDir).lexically_normal().string() << "/\n";
    std::cout << s.str() << std::flush;
  }
  return 0;
}
} // namespace tubevote
