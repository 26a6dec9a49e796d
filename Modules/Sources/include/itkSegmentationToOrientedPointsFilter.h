/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSegmentationToOrientedPointsFilter_h
#define itkSegmentationToOrientedPointsFilter_h

#include "itkCovariantVector.h"
#include "itkImage.h"
#include "itkMeshSource.h"
#include "itkOrientedPointSet.h"

#include <cstdint>
#include <ostream>
#include <type_traits>
#include <vector>

namespace itk
{
/** \brief Enums of SegmentationToOrientedPointsFilter.
 * \ingroup TubeVoteSources */
class SegmentationToOrientedPointsFilterEnums
{
public:
  /** Which voxels are foreground.
   * NonZero:   value != 0 (for float images, any non-zero value, NaN included).
   * Label:     value == Label.
   * Threshold: value < Threshold when InsideIsBelow (level sets), else
   *            value > Threshold. */
  enum class ForegroundMode : std::uint8_t
  {
    NonZero,
    Label,
    Threshold
  };
};

inline std::ostream &
operator<<(std::ostream & os, const SegmentationToOrientedPointsFilterEnums::ForegroundMode value)
{
  switch (value)
  {
    case SegmentationToOrientedPointsFilterEnums::ForegroundMode::NonZero:
      return os << "NonZero";
    case SegmentationToOrientedPointsFilterEnums::ForegroundMode::Label:
      return os << "Label";
    default:
      return os << "Threshold";
  }
}

/** \class SegmentationToOrientedPointsFilter
 * \brief Oriented boundary points of a 3D segmentation: the boundary voxels,
 * with the normalised gradient of the Gaussian-smoothed mask as inward normal.
 *
 * Steps: (a) a binary mask (uint8, 0/1) is built from the ForegroundMode;
 * (b) enclosed background cavities are filled (FillHoles, default on; a
 * cavity's boundary casts diverging rays and spurious votes, see METHOD.md,
 * "Enclosed cavities"); (c) the samples are the boundary voxels, foreground
 * voxels with a background face-neighbour, voxels on the image border
 * counting as having background outside; each is placed at its voxel centre
 * or, with SubVoxelPositioning, moved by one Newton step along the gradient
 * onto the 0.5 iso-surface of the mask smoothed at SubVoxelSigma (the step
 * is at most one voxel diagonal); (d) the normal is the normalised gradient of the mask
 * smoothed with a sampled Gaussian (Sigma, truncated at 4 Sigma, in physical
 * space with the image direction), +gradient since the mask is 1 inside.
 * Boundary voxels whose gradient is below 1e-3/Sigma (about 400 times weaker
 * than at a flat boundary) or non-finite are skipped and counted.
 *
 * Only the foreground bounding box plus a margin of 4 Sigma is processed, as
 * a padded mask which is background outside the input image, and the
 * Gaussian value and gradient are evaluated at the boundary voxels only
 * (MaskGaussianGradient, a separable sum over each one's neighbourhood): no
 * smoothed image, the work follows the boundary, not the box. It replaces
 * GradientRecursiveGaussianImageFilter on tiles of the box; the normals agree
 * with it within 0.1 degree (tested). Points come out
 * in slice, row, column order, so the output is identical for any number of
 * work units. Spacing, origin and direction are honoured: all output is in
 * physical space (mm).
 *
 * Default Sigma, by measurement (itkNoisyNormalsTest,
 * DISABLED_MeasureGradientSigma; Documentation/Method.md, "Robust normals"):
 * Y-branch and cylinder masks at 0.4 mm (r = 3.75-5 voxels), clean, with 35%
 * of the boundary layer flipped, with enclosed off-axis cavities, and both;
 * FillHoles on; fraction of the confident voxels within r/2 of the axis,
 * worst of the eight masks: sigma 0.5 voxel 0.49, 1 voxel 0.94, 1.5 voxels
 * 0.99, one voxel diagonal (1.73 voxels, the default) 0.99, 2 voxels 0.99,
 * 3 voxels 0.99; graph precision / recall >= 0.92 from 1.5 to 3 voxels
 * (the lowest figures are on the Y-branch, clean masks included: its
 * junction, not the boundary). Mean angular
 * error on 35% flips: 34, 13, 6.7, 5.8, 5.2, 5.7 degrees. Below 1.5 voxels
 * the flips leak into the normals; the default keeps a margin from there.
 *
 * \sa MeshToOrientedPointsFilter, PointCloudNormalEstimationFilter,
 * BinaryImageToLabelMapFilter, MaskGaussianGradient
 * \ingroup TubeVoteSources
 */
template <typename TInputImage, typename TOutputPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT SegmentationToOrientedPointsFilter : public MeshSource<TOutputPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SegmentationToOrientedPointsFilter);

  using Self = SegmentationToOrientedPointsFilter;
  using Superclass = MeshSource<TOutputPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(SegmentationToOrientedPointsFilter, MeshSource);

  using InputImageType = TInputImage;
  using InputPixelType = typename InputImageType::PixelType;
  using IndexType = typename InputImageType::IndexType;
  using RegionType = typename InputImageType::RegionType;
  using OutputPointSetType = TOutputPointSet;
  using OutputPointType = typename OutputPointSetType::PointType;
  using OutputNormalType = typename OutputPointSetType::PixelType;
  using ForegroundModeEnum = SegmentationToOrientedPointsFilterEnums::ForegroundMode;
  using MaskImageType = Image<std::uint8_t, 3>;

  static_assert(TInputImage::ImageDimension == 3, "SegmentationToOrientedPointsFilter needs a 3D image.");
  static_assert(std::is_arithmetic<InputPixelType>::value,
                "SegmentationToOrientedPointsFilter needs a scalar (label, binary or level-set) image.");
  static_assert(TOutputPointSet::PointDimension == 3, "SegmentationToOrientedPointsFilter needs a 3D point set.");

  void
  SetInput(const InputImageType * image);
  const InputImageType *
  GetInput() const;

  /** Foreground selection. Default: NonZero. */
  itkSetEnumMacro(ForegroundMode, ForegroundModeEnum);
  itkGetEnumMacro(ForegroundMode, ForegroundModeEnum);

  /** Foreground label in Label mode. Default: 1. */
  itkSetMacro(Label, InputPixelType);
  itkGetConstMacro(Label, InputPixelType);

  /** Iso-value in Threshold mode (image units). Default: 0. */
  itkSetMacro(Threshold, double);
  itkGetConstMacro(Threshold, double);

  /** In Threshold mode, inside is value < Threshold (true, the level-set
   * convention) or value > Threshold (false). Default: true. */
  itkSetMacro(InsideIsBelow, bool);
  itkGetConstMacro(InsideIsBelow, bool);
  itkBooleanMacro(InsideIsBelow);

  /** Fill enclosed background cavities before sampling. Default: true. */
  itkSetMacro(FillHoles, bool);
  itkGetConstMacro(FillHoles, bool);
  itkBooleanMacro(FillHoles);

  /** Move samples onto the 0.5 iso-surface of the smoothed mask. Default: false. */
  itkSetMacro(SubVoxelPositioning, bool);
  itkGetConstMacro(SubVoxelPositioning, bool);
  itkBooleanMacro(SubVoxelPositioning);

  /** Gaussian sigma of the gradient (mm). Default: 0, meaning automatic:
   * one voxel diagonal, the norm of the spacing vector. */
  itkSetMacro(Sigma, double);
  itkGetConstMacro(Sigma, double);

  /** Gaussian sigma (mm) of the value and gradient used by the sub-voxel
   * Newton step. Default: 0, meaning automatic: half the effective Sigma
   * (the 0.5 level of a smoothed indicator moves inward by about sigma^2
   * times the mean curvature, so positions want less smoothing than normals). */
  itkSetMacro(SubVoxelSigma, double);
  itkGetConstMacro(SubVoxelSigma, double);
  /** Results of the last update. */
  itkGetConstMacro(EffectiveSigma, double);
  itkGetConstMacro(EffectiveSubVoxelSigma, double);
  itkGetConstMacro(NumberOfBoundaryVoxels, SizeValueType);
  /** Boundary voxels skipped for a vanishing or non-finite gradient. */
  itkGetConstMacro(NumberOfZeroGradientVoxels, SizeValueType);
  /** Voxels added to the foreground by hole filling. */
  itkGetConstMacro(NumberOfFilledVoxels, SizeValueType);
  /** Index (in the input grid) of the voxel of each output point. */
  const std::vector<IndexType> &
  GetVoxelIndices() const
  {
    return m_VoxelIndices;
  }

protected:
  SegmentationToOrientedPointsFilter();
  ~SegmentationToOrientedPointsFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  /** The output point set takes no information from the image. */
  void
  GenerateOutputInformation() override
  {}
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using SizeType = typename InputImageType::SizeType;
  using SpacingType = typename InputImageType::SpacingType;
  struct ForegroundBox;
  struct BoundaryVoxels;
  struct OrientedVoxels;

  bool
  IsForeground(InputPixelType value) const;

  // The steps of GenerateData, in order.
  /** Bounding box and count of the foreground; throws when there is no boundary (none, or all foreground). */
  ForegroundBox
  FindForegroundBox(const InputImageType * input) const;
  /** The foreground of the box as a 0/1 mask, padded by 3 sigma of background so the smoothing sees an outside. */
  typename MaskImageType::Pointer
  MakePaddedMask(const InputImageType * input, const RegionType & box, double sigma) const;
  /** Fills the enclosed background cavities in place: their walls would give inward normals. */
  void
  FillCavities(MaskImageType * mask) const;
  /** The foreground voxels with a background face neighbour, in slice, row, column order, and the foreground count. */
  BoundaryVoxels
  FindBoundaryVoxels(const MaskImageType * mask, const RegionType & box) const;
  /** Normal (and point) of each boundary voxel: the Gaussian derivative evaluated at that voxel only, in parallel. */
  OrientedVoxels
  OrientBoundaryVoxels(const MaskImageType *          mask,
                       const std::vector<IndexType> & boundaryVoxels,
                       double                         sigma,
                       double                         subVoxelSigma) const;
  /** Boundary voxels with a normal: the output's size. */
  static SizeValueType
  CountValid(const OrientedVoxels & oriented);
  /** Sets the output's points and normals in slice, row, column order (throws if none); returns each one's voxel. */
  std::vector<IndexType>
  WriteOutput(const std::vector<IndexType> & boundaryVoxels, const OrientedVoxels & oriented, double sigma);

  ForegroundModeEnum m_ForegroundMode{ ForegroundModeEnum::NonZero };
  InputPixelType     m_Label{ 1 };
  double             m_Threshold{ 0.0 };
  bool               m_InsideIsBelow{ true };
  bool               m_FillHoles{ true };
  bool               m_SubVoxelPositioning{ false };
  double             m_Sigma{ 0.0 };
  double             m_SubVoxelSigma{ 0.0 };

  double                 m_EffectiveSigma{ 0.0 };
  double                 m_EffectiveSubVoxelSigma{ 0.0 };
  SizeValueType          m_NumberOfBoundaryVoxels{ 0 };
  SizeValueType          m_NumberOfZeroGradientVoxels{ 0 };
  SizeValueType          m_NumberOfFilledVoxels{ 0 };
  std::vector<IndexType> m_VoxelIndices;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSegmentationToOrientedPointsFilter.hxx"
#endif

#endif
