/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkAccumulationConfidenceImageFilter_h
#define itkAccumulationConfidenceImageFilter_h

#include "itkImageToImageFilter.h"
#include "itkLazyZeroImageContainer.h"
#include "itkNormalRayGeometry.h"
#include "itkOrientedPointSet.h"
#include "itkSimpleDataObjectDecorator.h"

#include <vector>

namespace itk
{
/** Where one ray found its accumulation maximum. */
struct RayMaximum
{
  /** Linear offset of the voxel in the accumulation buffer; -1 if the ray
   * crossed no voxel of the grid or cast no ray (zero normal). */
  OffsetValueType Offset{ -1 };
  /** Distance from the ray origin to the centre of that voxel, mm: the local
   * thickness of the surface at the point (paper, Sec. IV-A). */
  float Distance{ -1.0f };
  /** Accumulation value of that voxel. */
  uint32_t Accumulation{ 0 };

  bool
  operator==(const RayMaximum & other) const
  {
    return Offset == other.Offset && Distance == other.Distance && Accumulation == other.Accumulation;
  }
  bool
  operator!=(const RayMaximum & other) const
  {
    return !(*this == other);
  }
};

/** \class AccumulationConfidenceImageFilter
 * \brief Confidence vote and radius from an accumulation map.
 *
 * Each input point casts its ray again (same rays as
 * NormalAccumulationImageFilter: same AccumulationDistance) and finds the
 * voxel of strictly largest accumulation along it, the first one if several
 * tie. That voxel gets one confident vote. The outputs, on the grid of the
 * accumulation image (Kerautret et al., ICPR 2016, Sec. II-B and II-D):
 *  - output 0, confidence C(v) = votes(v) / A(v) in [0, 1], zero where
 *    A(v) < MinimumAccumulation;
 *  - output 1, the vote count votes(v);
 *  - output 2, the radius at v: the mean (or min, max, median: see
 *    RadiusEstimator) of the distances from v to the origins of the rays whose
 *    maximum is v; zero where no ray voted;
 *  - output 3, per point, its RayMaximum (voxel, distance, accumulation): the
 *    thickness map of the input surface.
 *
 * Parameters: AccumulationDistance / MaximumRadius (mm; as for the
 * accumulation filter, and they must match it); MinimumAccumulation (default
 * 3: fewer rays than that do not make a crossing); RadiusEstimator (default
 * Mean).
 *
 * Memory: the three output images plus 16 bytes per point; no per-voxel
 * containers (the median sorts the per-point results). Rays are traced in
 * parallel, each writing its own RayMaximum; votes and radii are then summed
 * in point order, so every output is bit-identical for any thread count.
 *
 * \sa NormalAccumulationImageFilter
 * \ingroup TubeVoteCore
 */
template <typename TInputPointSet = OrientedPointSet3,
          typename TAccumulationImage = Image<uint32_t, 3>,
          typename TOutputImage = Image<float, 3>>
class ITK_TEMPLATE_EXPORT AccumulationConfidenceImageFilter
  : public ImageToImageFilter<TAccumulationImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(AccumulationConfidenceImageFilter);

  using Self = AccumulationConfidenceImageFilter;
  using Superclass = ImageToImageFilter<TAccumulationImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(AccumulationConfidenceImageFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TAccumulationImage::ImageDimension;

  using InputPointSetType = TInputPointSet;
  using AccumulationImageType = TAccumulationImage;
  using VoteImageType = TAccumulationImage;
  using OutputImageType = TOutputImage;
  /** One entry per point. The allocator maps large arrays as lazily zeroed
   * huge pages (LazyZeroAllocator); otherwise a plain std::vector. */
  using RayMaximumContainer = std::vector<RayMaximum, LazyZeroAllocator<RayMaximum>>;
  using RayMaximumObjectType = SimpleDataObjectDecorator<RayMaximumContainer>;
  using DataObjectPointerArraySizeType = typename Superclass::DataObjectPointerArraySizeType;

  enum class RadiusEstimatorEnum
  {
    Mean,
    Minimum,
    Maximum,
    Median
  };

  /** The accumulation image (primary input). */
  void
  SetAccumulationImage(const AccumulationImageType * image)
  {
    this->SetInput(image);
  }
  const AccumulationImageType *
  GetAccumulationImage() const
  {
    return this->GetInput();
  }
  /** The oriented points that made the accumulation image. */
  void
  SetPointSet(const InputPointSetType * points);
  const InputPointSetType *
  GetPointSet() const;

  itkSetMacro(MaximumRadius, double);
  itkGetConstMacro(MaximumRadius, double);
  itkSetMacro(AccumulationDistance, double);
  itkGetConstMacro(AccumulationDistance, double);
  double
  GetEffectiveAccumulationDistance() const
  {
    return m_AccumulationDistance > 0.0 ? m_AccumulationDistance : 1.2 * m_MaximumRadius;
  }

  /** Confidence is zero where the accumulation is below this. Default 3. */
  itkSetMacro(MinimumAccumulation, uint32_t);
  itkGetConstMacro(MinimumAccumulation, uint32_t);

  /** How the per-voxel radius combines the distances of its voters. Default
   * Mean. */
  itkSetEnumMacro(RadiusEstimator, RadiusEstimatorEnum);
  itkGetEnumMacro(RadiusEstimator, RadiusEstimatorEnum);

  /** Output 0: the confidence image. */
  OutputImageType *
  GetConfidenceOutput()
  {
    return this->GetOutput(0);
  }
  /** Output 1: the vote counts. */
  VoteImageType *
  GetVotesOutput();
  /** Output 2: the radius image, mm. */
  OutputImageType *
  GetRadiusOutput();
  /** Output 3: per-point ray maxima (thickness). */
  RayMaximumObjectType *
  GetRayMaximaOutput();
  const RayMaximumContainer &
  GetRayMaxima() const;

  using RegionType = typename AccumulationImageType::RegionType;
  /** After Update(): the bounding region of the voxels that received a
   * vote (empty if none). Outside it the votes, the confidence and the
   * radius are all zero, so a writer or a later pass need not read there. */
  itkGetConstReferenceMacro(VotedRegion, RegionType);

  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

protected:
  AccumulationConfidenceImageFilter();
  ~AccumulationConfidenceImageFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  GenerateData() override;

private:
  double              m_MaximumRadius{ 0.0 };
  double              m_AccumulationDistance{ 0.0 };
  uint32_t            m_MinimumAccumulation{ 3 };
  RadiusEstimatorEnum m_RadiusEstimator{ RadiusEstimatorEnum::Mean };
  RegionType          m_VotedRegion;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkAccumulationConfidenceImageFilter.hxx"
#endif

#endif
