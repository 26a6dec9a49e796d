/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNormalAccumulationImageFilter_h
#define itkNormalAccumulationImageFilter_h

#include "itkImageSource.h"
#include "itkNormalRayGeometry.h"
#include "itkOrientedPointSet.h"

namespace itk
{
/** \class NormalAccumulationImageFilter
 * \brief Normal-vector accumulation map: how many rays cross each voxel.
 *
 * Every input point p (with inward normal n as point data) casts a digital
 * ray from p along n of length AccumulationDistance (mm). The output voxel
 * value counts the rays that cross the voxel, each ray counting once per
 * voxel (Kerautret et al., ICPR 2016, Sec. II-A). The traversal is the exact
 * DigitalRayTraversal, clipped to the output domain.
 *
 * The output grid is either set explicitly (Spacing, Origin, Direction and a
 * non-zero Size, or SetOutputParametersFromImage()) or derived from the points:
 * the bounding box of the points in the Direction frame, grown by the
 * accumulation distance plus one voxel, at the given Spacing. Deriving the
 * grid needs the points, so the input is brought up to date during
 * GenerateOutputInformation().
 *
 * Parameters (mm): AccumulationDistance (default 0: 1.2 x MaximumRadius, the
 * paper's d_acc = r_max + r_max / 5); MaximumRadius (default 0, unset); one of
 * the two must be positive. Spacing defaults to 1 mm, Direction to identity.
 * With Bidirectional on (default off) each point casts its ray along +n and -n,
 * which the automatic orientation uses. MaximumNumberOfBytes (default: an
 * eighth of the physical memory) bounds the output image; a larger grid throws
 * with the bytes needed against the budget.
 *
 * Points with a zero normal cast no ray and are counted
 * (GetNumberOfSkippedPoints()); a NaN or infinite coordinate or normal throws.
 * Multi-threaded over points with atomic increments: the counts are sums of
 * integers, so the image is bit-identical for any number of threads.
 *
 * \sa AccumulationConfidenceImageFilter, DigitalRayTraversal
 * \ingroup TubeVoteCore
 */
template <typename TInputPointSet = OrientedPointSet3, typename TOutputImage = Image<uint32_t, 3>>
class ITK_TEMPLATE_EXPORT NormalAccumulationImageFilter : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(NormalAccumulationImageFilter);

  using Self = NormalAccumulationImageFilter;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(NormalAccumulationImageFilter, ImageSource);

  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;

  using InputPointSetType = TInputPointSet;
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename OutputImageType::PixelType;
  using SpacingType = typename OutputImageType::SpacingType;
  using PointType = typename OutputImageType::PointType;
  using DirectionType = typename OutputImageType::DirectionType;
  using SizeType = typename OutputImageType::SizeType;
  using RegionType = typename OutputImageType::RegionType;

  static_assert(std::is_integral<OutputPixelType>::value, "The accumulation image must have an integer pixel type");

  using Superclass::SetInput;
  /** The oriented points (inward unit normals as point data). */
  void
  SetInput(const InputPointSetType * points);
  const InputPointSetType *
  GetInput() const;

  /** Largest tube radius r_max, mm. Default 0 (unset). */
  itkSetMacro(MaximumRadius, double);
  itkGetConstMacro(MaximumRadius, double);
  /** Ray length d_acc, mm. Default 0: 1.2 x MaximumRadius. */
  itkSetMacro(AccumulationDistance, double);
  itkGetConstMacro(AccumulationDistance, double);
  /** The ray length in use: AccumulationDistance, or 1.2 x MaximumRadius. */
  double
  GetEffectiveAccumulationDistance() const;

  /** Output grid. Size zero (default) means: derive origin and size from the
   * points' bounding box. Spacing default 1 mm, Direction default identity. */
  itkSetMacro(Spacing, SpacingType);
  itkGetConstReferenceMacro(Spacing, SpacingType);
  itkSetMacro(Origin, PointType);
  itkGetConstReferenceMacro(Origin, PointType);
  itkSetMacro(Direction, DirectionType);
  itkGetConstReferenceMacro(Direction, DirectionType);
  itkSetMacro(Size, SizeType);
  itkGetConstReferenceMacro(Size, SizeType);
  /** Copies spacing, origin, direction and size from an image (e.g. the
   * segmented volume, so that the maps overlay it). */
  void
  SetOutputParametersFromImage(const ImageBase<ImageDimension> * image);

  /** Cast each ray along +n and -n. Default off. */
  itkSetMacro(Bidirectional, bool);
  itkGetConstMacro(Bidirectional, bool);
  itkBooleanMacro(Bidirectional);

  /** Memory budget for the output image, bytes. Default: an eighth of the
   * physical memory. */
  itkSetMacro(MaximumNumberOfBytes, double);
  itkGetConstMacro(MaximumNumberOfBytes, double);

  /** Whether GenerateData maps the output on huge pages (2 MiB): when the
   * rays' voxels, estimated as points x sides x (d_acc / smallest spacing +
   * 1), reach 1/8 of the grid's voxels; else 4 KiB pages. The memory model
   * (tubevote::TouchedMapBytes) applies the same rule. */
  static bool
  MapsHugePages(double numberOfPoints, bool bidirectional, double accumulationDistance, double minimumSpacing,
                double gridVoxels)
  {
    const double rayVoxels =
      numberOfPoints * (bidirectional ? 2.0 : 1.0) * (accumulationDistance / minimumSpacing + 1.0);
    return 8.0 * rayVoxels >= gridVoxels;
  }

  /** Points skipped because their normal is zero (after Update()). */
  itkGetConstMacro(NumberOfSkippedPoints, SizeValueType);
  /** Voxels visited by all rays together (after Update()). */
  itkGetConstMacro(NumberOfVisits, SizeValueType);

protected:
  NormalAccumulationImageFilter();
  ~NormalAccumulationImageFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateOutputInformation() override;
  void
  GenerateData() override;

private:
  double        m_MaximumRadius{ 0.0 };
  double        m_AccumulationDistance{ 0.0 };
  SpacingType   m_Spacing{ 1.0 };
  PointType     m_Origin{ 0.0 };
  DirectionType m_Direction;
  SizeType      m_Size{ { 0 } };
  bool          m_Bidirectional{ false };
  double        m_MaximumNumberOfBytes{ GetDefaultTubeVoteMemoryBudget() };
  SizeValueType m_NumberOfSkippedPoints{ 0 };
  SizeValueType m_NumberOfVisits{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkNormalAccumulationImageFilter.hxx"
#endif

#endif
