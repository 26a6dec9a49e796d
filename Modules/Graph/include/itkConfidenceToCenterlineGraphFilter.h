/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkConfidenceToCenterlineGraphFilter_h
#define itkConfidenceToCenterlineGraphFilter_h

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraph.h"
#include "itkImage.h"
#include "itkProcessObject.h"
#include "itkSimpleDataObjectDecorator.h"

#include <vector>

namespace itk
{
/** \class ConfidenceToCenterlineGraphFilter
 * \brief Geodesic centerline graph from the confidence, accumulation and
 * radius maps (Kerautret et al., ICPR 2016, Sec. III and Fig. 6).
 *
 * 1. Centerline voxels: confidence >= ConfidenceThreshold and accumulation >=
 *    MinimumAccumulation. The work is done on their bounding box grown by the
 *    dilation distance, so a small object in a big volume costs little.
 * 2. They are dilated by DilationDistance (mm: a FlatStructuringElement of
 *    the voxel offsets strictly closer than that physical distance, a true
 *    ball even for anisotropic spacing, painted around each centerline
 *    voxel; the default 2h gives the 3 x 3 x 3 cube) so that
 *    neighbouring centerline voxels connect. From here on the work follows
 *    the sorted list of dilated voxels: no image of the crop is allocated,
 *    so the memory scales with the set, not with its bounding box.
 * 3. Connected components (face connectivity; SparseFaceComponents, over
 *    the list, which says why not ConnectedComponentImageFilter) of the
 *    dilated set; each with
 *    at least MinimumComponentSize centerline voxels is kept, up to
 *    MaximumNumberOfComponents (largest first; 0 = no limit). The number
 *    dropped for either reason is reported.
 * 4. One fast marching (unit speed inside the set, zero outside:
 *    SparseFastMarching, which gives FastMarchingImageFilter's times over
 *    the list and says why it is not that filter) from one start voxel per
 *    component: the centerline
 *    voxel of largest accumulation, or of largest radius (StartRule); or the
 *    set voxel nearest to StartPoint for the component that holds it.
 * 5. The geodesic distance is cut into intervals of GeodesicInterval (mm);
 *    the voxels of each interval are split into connected components (of
 *    the even intervals and of the odd ones: face neighbours are at most
 *    one interval apart, as the interval
 *    is at least the grid step), each making one vertex at the
 *    barycentre of its centerline voxels (of all its voxels if it has none).
 *    Vertices of adjacent regions in consecutive intervals are joined: a
 *    split region marks a branching, and fronts meeting around a loop close
 *    a cycle.
 *
 * Vertex radius: the mean distance of all the rays whose maximum lies in the
 * region, i.e. the mean of the radius image over the region's centerline
 * voxels weighted by their votes (confidence x accumulation). A vertex whose
 * region holds no voted voxel takes the radius of its nearest neighbour in
 * the graph. Vertex accumulation: the largest in the region; confidence: the
 * mean over its centerline voxels.
 *
 * Optional input: the rays' maxima (SetRayMaxima, output 3 of
 * AccumulationConfidenceImageFilter). The votes, hence the confidence, are
 * nonzero only at the rays' maxima, so with them step 1 examines those
 * voxels instead of scanning the whole confidence image: the same graph, in
 * time proportional to the rays rather than to the grid (a 10-unit grid over
 * the hemibrain neuron is 8e9 voxels for 1e6 rays). Without them (the
 * default) the whole image is scanned, and any confidence image will do.
 *
 * Defaults follow the reference code in voxels times the grid step h (the
 * largest spacing): DilationDistance 2h, GeodesicInterval 3h (0 = these
 * defaults); ConfidenceThreshold 0.5; MinimumAccumulation 0;
 * MinimumComponentSize 2 voxels. The filter throws when no voxel passes the
 * threshold, naming the largest confidence found. Graph coordinates are
 * physical (LPS for ITK images).
 *
 * \sa AccumulationConfidenceImageFilter, CenterlineGraph
 * \ingroup TubeVoteGraph
 */
template <typename TConfidenceImage = Image<float, 3>,
          typename TAccumulationImage = Image<uint32_t, 3>,
          typename TRadiusImage = TConfidenceImage>
class ITK_TEMPLATE_EXPORT ConfidenceToCenterlineGraphFilter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ConfidenceToCenterlineGraphFilter);

  using Self = ConfidenceToCenterlineGraphFilter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(ConfidenceToCenterlineGraphFilter, ProcessObject);

  static constexpr unsigned int ImageDimension = TConfidenceImage::ImageDimension;
  static_assert(ImageDimension == 3, "The centerline graph is three-dimensional");

  using ConfidenceImageType = TConfidenceImage;
  using AccumulationImageType = TAccumulationImage;
  using RadiusImageType = TRadiusImage;
  using GraphType = CenterlineGraph;
  using PointType = typename ConfidenceImageType::PointType;
  using RegionType = typename ConfidenceImageType::RegionType;

  enum class StartRuleEnum
  {
    MaximumAccumulation,
    MaximumRadius
  };

  void
  SetConfidenceImage(const ConfidenceImageType * image)
  {
    this->SetNthInput(0, const_cast<ConfidenceImageType *>(image));
  }
  const ConfidenceImageType *
  GetConfidenceImage() const
  {
    return static_cast<const ConfidenceImageType *>(this->ProcessObject::GetInput(0));
  }
  void
  SetAccumulationImage(const AccumulationImageType * image)
  {
    this->SetNthInput(1, const_cast<AccumulationImageType *>(image));
  }
  const AccumulationImageType *
  GetAccumulationImage() const
  {
    return static_cast<const AccumulationImageType *>(this->ProcessObject::GetInput(1));
  }
  void
  SetRadiusImage(const RadiusImageType * image)
  {
    this->SetNthInput(2, const_cast<RadiusImageType *>(image));
  }
  const RadiusImageType *
  GetRadiusImage() const
  {
    return static_cast<const RadiusImageType *>(this->ProcessObject::GetInput(2));
  }

  using RayMaximumContainer = std::vector<RayMaximum, LazyZeroAllocator<RayMaximum>>;
  using RayMaximumObjectType = SimpleDataObjectDecorator<RayMaximumContainer>;
  /** The rays' maxima that voted for the confidence image (optional; see
   * the class comment). Their offsets index the confidence buffer. */
  void
  SetRayMaxima(const RayMaximumObjectType * maxima)
  {
    this->SetNthInput(3, const_cast<RayMaximumObjectType *>(maxima));
  }
  const RayMaximumObjectType *
  GetRayMaxima() const
  {
    return static_cast<const RayMaximumObjectType *>(this->ProcessObject::GetInput(3));
  }

  GraphType *
  GetOutput()
  {
    return static_cast<GraphType *>(this->ProcessObject::GetOutput(0));
  }

  /** Centerline voxels have at least this confidence. Default 0.5. */
  itkSetMacro(ConfidenceThreshold, double);
  itkGetConstMacro(ConfidenceThreshold, double);
  /** ... and at least this accumulation. Default 0. */
  itkSetMacro(MinimumAccumulation, double);
  itkGetConstMacro(MinimumAccumulation, double);
  /** Dilation radius, mm. Default 0: twice the grid step. */
  itkSetMacro(DilationDistance, double);
  itkGetConstMacro(DilationDistance, double);
  /** Geodesic interval deltaG, mm. Default 0: three grid steps. Must be at
   * least the largest spacing. */
  itkSetMacro(GeodesicInterval, double);
  itkGetConstMacro(GeodesicInterval, double);
  itkSetEnumMacro(StartRule, StartRuleEnum);
  itkGetEnumMacro(StartRule, StartRuleEnum);
  /** Largest number of components kept, largest first. Default 0: all. */
  itkSetMacro(MaximumNumberOfComponents, SizeValueType);
  itkGetConstMacro(MaximumNumberOfComponents, SizeValueType);
  /** Components with fewer centerline voxels are dropped. Default 2. */
  itkSetMacro(MinimumComponentSize, SizeValueType);
  itkGetConstMacro(MinimumComponentSize, SizeValueType);

  /** Optional start point (physical): the component holding the set voxel
   * nearest to it starts there, even when the point lies outside the set. */
  void
  SetStartPoint(const PointType & point);
  void
  ClearStartPoint();

  using SpacingType = typename ConfidenceImageType::SpacingType;
  using OffsetType = Offset<ImageDimension>;

  /** The dilation's structuring element (step 2): the voxel offsets o with
   * |spacing * o| strictly below `distance` (mm, with a relative margin of
   * 1e-9 against rounding), x fastest. The filter paints these around each
   * centerline voxel; a memory estimate can count them. The offsets are
   * built, so a `distance` of many grid steps costs its volume in voxels. */
  static std::vector<OffsetType>
  GetDilationOffsets(const SpacingType & spacing, double distance);

  /** The distances in use (mm), after defaults are resolved. */
  double
  GetEffectiveDilationDistance() const;
  double
  GetEffectiveGeodesicInterval() const;

  /** After Update(): centerline voxels, components kept and dropped. */
  itkGetConstMacro(NumberOfCenterlineVoxels, SizeValueType);
  itkGetConstMacro(NumberOfComponents, SizeValueType);
  itkGetConstMacro(NumberOfDroppedComponents, SizeValueType);

  using Superclass::MakeOutput;
  DataObjectPointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

protected:
  ConfidenceToCenterlineGraphFilter();
  ~ConfidenceToCenterlineGraphFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateInputRequestedRegion() override;
  void
  GenerateData() override;

private:
  using IndexType = typename RegionType::IndexType;
  /** The crop's geometry (index to physical point); never allocated. */
  using GeometryImageType = Image<uint8_t, ImageDimension>;
  struct CenterlineVoxels;
  struct CropGrid;
  struct Components;
  struct Regions;
  struct RegionStatistics;
  struct RegionVertices;

  double
  GetGridStep() const;

  // The steps of GenerateData, in order.
  /** Throws unless the three input images share one grid: the steps index them with one offset. */
  void
  CheckSameGrid(const ConfidenceImageType *   confidence,
                const AccumulationImageType * accumulation,
                const RadiusImageType *       radius) const;
  /** A voted voxel that passes both thresholds: the test of a centerline voxel, the same in both scans. */
  bool
  IsCenterlineVoxel(double confidence, double accumulation) const;
  /** The centerline voxels, from the rays' maxima when given, else by a scan; throws when there is none. */
  CenterlineVoxels
  FindCenterlineVoxels(const ConfidenceImageType * confidence, const AccumulationImageType * accumulation) const;
  /** Centerline voxels among the rays' maxima only: the votes are nonzero nowhere else. */
  CenterlineVoxels
  FindVotedCenterlineVoxels(const ConfidenceImageType * confidence, const AccumulationImageType * accumulation) const;
  /** Centerline voxels by a scan of the whole image, for a confidence image without its rays. */
  CenterlineVoxels
  ScanCenterlineVoxels(const ConfidenceImageType * confidence, const AccumulationImageType * accumulation) const;
  /** The crop around the centerline voxels: the work then costs their extent, not the image's. */
  static CropGrid
  MakeCropGrid(const CenterlineVoxels & centerline, const ConfidenceImageType * confidence, double dilation);
  /** Full-image offsets to crop offsets, in the same (raster) order. */
  static std::vector<SizeValueType>
  ToCropOffsets(const std::vector<SizeValueType> & fullOffsets, const CropGrid & grid);
  /** The dilated set, as a sorted list: balls around the centerline voxels, so that neighbours connect. */
  static std::vector<SizeValueType>
  DilateCenterlineVoxels(const std::vector<SizeValueType> & centerVoxels,
                         const CropGrid &                   grid,
                         const SpacingType &                spacing,
                         double                             dilation);
  /** Face-connected components of the dilated set, and of each centerline voxel, to rank them. */
  Components
  LabelComponents(const std::vector<SizeValueType> & domain,
                  const std::vector<SizeValueType> & centerVoxels,
                  const CropGrid &                   grid) const;
  /** The components kept, most centerline voxels first, after MinimumComponentSize and MaximumNumberOfComponents. */
  std::vector<uint32_t>
  RankComponents(const Components & components) const;
  /** Drops the unranked components' voxels (throws if none is ranked); returns rank + 1 per component, 0: dropped. */
  std::vector<uint32_t>
  DropUnrankedComponents(const std::vector<uint32_t> & ranked,
                         std::vector<SizeValueType> &  domain,
                         Components &                  components) const;
  /** One start voxel per kept component (StartRule, or StartPoint for its component): the fronts' origins. */
  std::vector<SizeValueType>
  FindStartVoxels(const std::vector<SizeValueType> & centerVoxels,
                  const std::vector<SizeValueType> & domain,
                  const Components &                 components,
                  const std::vector<uint32_t> &      kept,
                  std::size_t                        numberOfKept,
                  const CropGrid &                   grid,
                  const AccumulationImageType *      accumulation,
                  const RadiusImageType *            radius) const;
  /** Geodesic distance from the start voxels inside the set (fast marching at unit speed), per set voxel. */
  static std::vector<float>
  GeodesicDistance(const std::vector<SizeValueType> & domain,
                   const std::vector<SizeValueType> & seed,
                   const CropGrid &                   grid,
                   const SpacingType &                spacing);
  /** The geodesic interval of each set voxel (+ 1; 0: unreached), which the regions split. */
  static std::vector<uint32_t>
  GeodesicLevels(const std::vector<float> & arrival, double interval);
  /** The connected regions of equal interval: one vertex each. */
  static Regions
  SplitLevelsIntoRegions(const std::vector<SizeValueType> & domain,
                         const std::vector<uint32_t> &      levelOf,
                         const CropGrid &                   grid);
  /** Sums over each region's voxels and centerline voxels, from which its vertex is made. */
  static std::vector<RegionStatistics>
  MeasureRegions(const std::vector<SizeValueType> & domain,
                 const Components &                 components,
                 const std::vector<uint32_t> &      kept,
                 const std::vector<uint32_t> &      levelOf,
                 const Regions &                    regions,
                 const CropGrid &                   grid,
                 const ConfidenceImageType *        confidence,
                 const AccumulationImageType *      accumulation,
                 const RadiusImageType *            radius);
  /** One vertex per region, in a deterministic order (component, level, first voxel). */
  static RegionVertices
  AddRegionVertices(const std::vector<RegionStatistics> & stats, GraphType * graph);
  /** Edges between face-adjacent regions of consecutive intervals: branchings split, loops close. */
  static void
  AddRegionEdges(const std::vector<SizeValueType> &           domain,
                 const Regions &                              regions,
                 const std::vector<RegionStatistics> &        stats,
                 const std::vector<GraphType::VertexIdType> & vertexOf,
                 const CropGrid &                             grid,
                 GraphType *                                  graph);
  /** Vertices without a voted voxel take the radius of their nearest graph neighbour. */
  static void
  PropagateRadius(std::vector<bool> hasRadius, GraphType * graph);

  double        m_ConfidenceThreshold{ 0.5 };
  double        m_MinimumAccumulation{ 0.0 };
  double        m_DilationDistance{ 0.0 };
  double        m_GeodesicInterval{ 0.0 };
  StartRuleEnum m_StartRule{ StartRuleEnum::MaximumAccumulation };
  SizeValueType m_MaximumNumberOfComponents{ 0 };
  SizeValueType m_MinimumComponentSize{ 2 };
  PointType     m_StartPoint{ 0.0 };
  bool          m_HasStartPoint{ false };

  SizeValueType m_NumberOfCenterlineVoxels{ 0 };
  SizeValueType m_NumberOfComponents{ 0 };
  SizeValueType m_NumberOfDroppedComponents{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkConfidenceToCenterlineGraphFilter.hxx"
#endif

#endif
