/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPipeline_h
#define tvPipeline_h

#include "itkCenterlineGraph.h"
#include "itkCenterlineGraphMeasurements.h"
#include "itkMesh.h"
#include "itkOrientedPointSet.h"
#include "tvForegroundRule.h"
#include "tvPipelineInputKind.h"
#include "tvPipelineMonitor.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace tubevote
{
/** \brief The input of RunPipeline, in memory (a front end reads the file).
 * - Mesh: `mesh`, triangles (tvMeshIO's TriangleMeshType), wound outward
 *   unless the orientation says otherwise;
 * - PointCloud: `points`; `hasNormals` when the normals are given (outward
 *   unless the orientation is inward), else they are estimated by PCA;
 * - Volume: `grid` and `volume`, the ForegroundBox of a mask, label map or
 *   level set (CropToForegroundBox); the foreground rule comes from the
 *   parameters (label, threshold, insideBelow). Or `grid` and `mask`
 *   (MakeMaskVolumeInput): the rule already applied, a 0/1 mask of the
 *   foreground's box plus one voxel (MakeForegroundMask), 1 byte a voxel
 *   where the float box costs 4; the rule of the parameters is then unused.
 * `name` names the input in error messages (the file path); `notes` are
 * what reading it met (e.g. skipped faces), reported first in the summary.
 * @pre The point set is not modified (given normals are copied). */
struct PipelineInput
{
  using MeshType = itk::Mesh<float, 3>;
  using PointSetType = itk::OrientedPointSet3;

  PipelineInputKind        kind{ PipelineInputKind::Mesh };
  std::string              name;
  MeshType::Pointer        mesh;
  PointSetType::Pointer    points;
  bool                     hasNormals{ false };
  VolumeImageType::Pointer grid;
  VolumeImageType::Pointer volume;
  ForegroundMaskImageType::Pointer mask;
  std::vector<std::string> notes;
};

/** Normal orientation: auto (vote per face or point), winding (meshes: one
 * vote per consistently wound patch), outward, inward. */
enum class NormalOrientation
{
  Auto,
  Winding,
  Outward,
  Inward
};

/** Start voxel of each graph component. */
enum class GraphStartRule
{
  MaximumAccumulation,
  MaximumRadius
};

/** \brief Every algorithmic option of `tubevote centerline`, with the same
 * defaults. Lengths in mm. The command line's option is named per field. */
struct PipelineParameters
{
  double            rmax{ 0.0 };      ///< --rmax: largest radius; required for meshes and clouds; 0 for volumes: estimated
  double            gridStep{ 0.0 };  ///< --grid-step; 0: mean edge (meshes), mean neighbour spacing (clouds, coarser when noisy); volumes: their grid
  double            confidenceThreshold{ 0.5 }; ///< --confidence-threshold, in [0, 1]
  unsigned          minimumAccumulation{ 3 };   ///< --min-accumulation: confidence 0 where fewer rays cross
  NormalOrientation orientation{ NormalOrientation::Auto }; ///< --orientation
  double            normalSmoothing{ -1.0 }; ///< --normal-smoothing; < 0: max(2 x grid step, r_max / 10); 0: off. Clouds without normals: > 0 is the PCA radius
  double            sampleSpacing{ -1.0 };   ///< --sample-spacing (meshes); < 0: 2 x grid step when the grid is finer than the mean edge, else 0 (one ray per face)
  double            dilation{ 0.0 };         ///< --dilation; 0: 2 x grid step
  double            geodesicInterval{ 0.0 }; ///< --geodesic-interval; 0: 3 x grid step
  GraphStartRule    startRule{ GraphStartRule::MaximumAccumulation }; ///< --start-rule
  bool              cleanup{ true };         ///< not --no-cleanup
  bool              refinement{ true };      ///< not --no-refine
  double            spurFactor{ 2.0 };       ///< --spur-length, radii
  double            gapFactor{ 4.0 };        ///< --bridge-gap, radii
  double            gapAngle{ 45.0 };        ///< --bridge-angle, degrees
  double            minLength{ 0.0 };        ///< --min-length; 0: keep all
  itk::Vector<double, 3> referenceAxis{ MakeZAxis() }; ///< --reference-axis (branch table angles)
  double label{ std::numeric_limits<double>::quiet_NaN() };     ///< --label (volumes); NaN: every non-zero voxel. Tags the graph's vertices
  double threshold{ std::numeric_limits<double>::quiet_NaN() }; ///< --threshold (volumes); NaN: none
  bool   insideBelow{ true };  ///< --inside below|above, with a threshold
  double sigma{ 0.0 };         ///< --sigma (volumes): gradient sigma; 0: one voxel diagonal
  bool   nativeGrid{ false };  ///< --native-grid (volumes): vote on an anisotropic grid as it is; off: resample to its finest spacing (tvIsotropicResampling.h)
  unsigned threads{ 0 };       ///< --threads; 0: ITK's global default. > 0: ITK's global thread counts for the run, restored after it
  double memoryBudget{ 0.0 };  ///< --max-memory, bytes; 0: DefaultMemoryBudget()
  double extraPeakBytes{ 0.0 }; ///< bytes the caller adds at the peak (the CLI: its writers, and a map pasted into the full grid)
  bool   keepMaps{ true };     ///< keep the maps in the result (else only PipelineMapsEvent shows them)

  static itk::Vector<double, 3>
  MakeZAxis()
  {
    itk::Vector<double, 3> z;
    z[0] = 0.0;
    z[1] = 0.0;
    z[2] = 1.0;
    return z;
  }
};

/** The foreground rule of the parameters (threshold, else label, else every
 * non-zero voxel). */
ForegroundRule
MakeForegroundRule(const PipelineParameters & parameters);

/** Inputs from in-memory data. `name` names the input in error messages. */
PipelineInput
MakeMeshInput(const PipelineInput::MeshType * mesh, const std::string & name);
PipelineInput
MakePointCloudInput(const PipelineInput::PointSetType * points, bool hasNormals, const std::string & name);

/** A volume input from a mask, label map or level set of any scalar pixel
 * type: its ForegroundBox under the parameters' foreground rule (the
 * image itself is not kept). Throws InputError when the foreground is
 * empty. */
template <typename TImage>
PipelineInput
MakeVolumeInput(const TImage * image, const PipelineParameters & parameters, const std::string & name)
{
  const ForegroundBox box = CropToForegroundBox(image, MakeForegroundRule(parameters), name);
  PipelineInput       input;
  input.kind = PipelineInputKind::Volume;
  input.name = name;
  input.grid = box.grid;
  input.volume = box.volume;
  return input;
}

/** A volume input as the mask of its foreground under the parameters' rule
 * (MakeForegroundMask): no float copy. The mask's origin is that of the
 * float ForegroundBox (CropToForegroundBox: the box plus one voxel, clipped
 * to the image, starts at index 0), so every physical position is computed
 * as from MakeVolumeInput and the run gives the same graph. Any scalar
 * pixel type; the image is not kept. Throws InputError when the foreground
 * is empty or fills the whole image (no boundary). */
template <typename TImage>
PipelineInput
MakeMaskVolumeInput(const TImage * image, const PipelineParameters & parameters, const std::string & name)
{
  PipelineInput input;
  input.kind = PipelineInputKind::Volume;
  input.name = name;
  input.grid = VolumeImageType::New();
  input.grid->CopyInformation(image);
  input.grid->SetRegions(image->GetLargestPossibleRegion()); // never allocated
  input.mask = MakeForegroundMask(image, MakeForegroundRule(parameters), name);
  const auto          largest = image->GetLargestPossibleRegion();
  itk::ImageRegion<3> crop = input.mask->GetLargestPossibleRegion();
  crop.Crop(largest);
  if (crop == largest)
  {
    // The box reaches every face of the image: count, once, for a full mask.
    std::size_t count = 0;
    const auto * buffer = input.mask->GetBufferPointer();
    for (std::size_t k = 0; k < input.mask->GetBufferedRegion().GetNumberOfPixels(); ++k)
      count += buffer[k];
    if (count == largest.GetNumberOfPixels())
      throw InputError(name, "the foreground fills the whole image (" + std::to_string(count) +
                               " voxels): no boundary");
  }
  itk::Point<double, 3> origin;
  image->TransformIndexToPhysicalPoint(crop.GetIndex(), origin);
  itk::ImageRegion<3> region = input.mask->GetLargestPossibleRegion();
  for (unsigned k = 0; k < 3; ++k)
    region.SetIndex(k, region.GetIndex(k) - crop.GetIndex(k));
  input.mask->SetOrigin(origin);
  input.mask->SetRegions(region); // the same buffer, re-indexed
  return input;
}

/** \brief What the run did: the command line's summary lines and the run
 * section of centerline.json (parameters in use, extraction counts). */
struct PipelineSummary
{
  PipelineInputKind kind{ PipelineInputKind::Mesh };
  std::size_t       numberOfPoints{ 0 }; ///< oriented points (rays) that voted
  double            gridStep{ 0.0 };
  double            rmax{ 0.0 };
  bool              rmaxEstimated{ false };
  double            accumulationDistance{ 0.0 };
  double            normalSmoothing{ 0.0 }; ///< radius in use (0 where none ran: volumes, PCA clouds)
  double            sampleSpacing{ 0.0 };   ///< meshes: the face sampling in use (0: one ray per face)
  double            dilation{ 0.0 };
  double            geodesicInterval{ 0.0 };
  itk::Size<3>      gridSize{ { 0, 0, 0 } }; ///< the accumulation grid, voxels
  std::size_t       centerlineVoxels{ 0 };
  std::size_t       minimumComponentSize{ 0 };
  std::size_t       maximumNumberOfComponents{ 0 };
  std::size_t       componentsExtracted{ 0 };
  std::size_t       componentsDroppedBySize{ 0 };
  std::size_t       componentsDroppedByLength{ 0 }; ///< 0 without clean-up
  std::size_t       gapsBridged{ 0 };               ///< 0 without clean-up
  std::size_t       spursPruned{ 0 };
  std::size_t       junctionsMerged{ 0 };
  bool              foregroundMask{ false };        ///< the graph was joined along the input's foreground
  std::size_t       sheetVerticesRemoved{ 0 };      ///< vertices on the waist where two tubes touch (clean-up)
  std::size_t       foregroundBridges{ 0 };
  std::size_t       surfaceCenteredVertices{ 0 }; ///< meshes without an inside: vertices moved to their inscribed circle's centre
  std::size_t       surfaceBridges{ 0 };            ///< meshes without an inside: components joined because one surface piece votes for them
  std::size_t       recoveredBranches{ 0 };         ///< branches traced from the uncovered surface (with the mask)
  bool              meshInsideMask{ false };        ///< the mask is the inside of a closed mesh
  std::size_t       verticesMoved{ 0 };             ///< refinement
  double            medianDisplacement{ 0.0 };      ///< refinement, mm
  double            estimatedPeakBytes{ 0.0 };
  double            memoryBudget{ 0.0 };
  std::vector<std::string>                    notes;     ///< what was skipped, resampled or overridden
  std::vector<std::pair<std::string, double>> stepTimes; ///< seconds per step
};

/** \brief The outputs of RunPipeline. */
struct PipelineResult
{
  itk::CenterlineGraph::Pointer  graph;
  PipelineMaps                   maps;      ///< empty unless keepMaps
  itk::OrientedPointSet3::Pointer points;  ///< the points that voted (oriented, smoothed)
  /** Thickness (distance to the ray maximum, mm) per mesh face (area-
   * weighted over its rays) or per point; NaN where no ray found one. */
  std::vector<float>                    thickness;
  std::vector<itk::BranchMeasurement>   branches;   ///< against referenceAxis
  std::vector<itk::ComponentSummary>    components;
  PipelineSummary                       summary;
};

/** Checks the ranges of the parameters (the command line calls it before
 * reading; RunPipeline again): throws UsageError naming the bad value. */
void
VerifyPipelineParameters(const PipelineParameters & parameters);

/** Number of steps RunPipeline reports for this input and parameters (for
 * a progress bar; some may not run, e.g. smoothing of PCA normals). */
std::size_t
PipelineStepCount(PipelineInputKind kind, const PipelineParameters & parameters);

/** \brief The whole run: input -> oriented points (Sources) -> automatic
 * orientation and normal smoothing -> accumulation, confidence, graph,
 * clean-up, refinement (OrientedPointsToCenterlineGraphFilter, with the
 * volume's foreground as its mask) -> measurements.
 *
 * The command line, the Slicer module (the same executable) and the
 * examples call it; it prints nothing and writes no file. Defaults are
 * resolved as the command line documents them (grid step, sampling,
 * smoothing, dilation, r_max of volumes), and the memory model
 * (CheckMemoryBudget) is checked before the vote. `monitor`, optional,
 * receives the steps and progress and can abort the run.
 * Throws UsageError for bad parameters or a run over the memory budget,
 * InputError for unusable input, itk::ExceptionObject from the filters
 * (e.g. no voxel above the confidence threshold), itk::ProcessAborted
 * when aborted. The result does not depend on the number of threads. */
PipelineResult
RunPipeline(const PipelineInput & input, const PipelineParameters & parameters,
            PipelineMonitor * monitor = nullptr);
} // namespace tubevote

#endif
