/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNormalOrientationVoteFilter_h
#define itkNormalOrientationVoteFilter_h

#include "itkImage.h"
#include "itkMeshSource.h"
#include "itkNormalRayGeometry.h"
#include "itkOrientedPointSet.h"

#include <cstdint>
#include <ostream>
#include <vector>

namespace itk
{
/** \brief Enums of NormalOrientationVoteFilter.
 * \ingroup TubeVoteCore */
class NormalOrientationVoteFilterEnums
{
public:
  /** What a ray's score is. Maximum: the largest accumulation it crosses (the
   * reference's rule for point clouds). Sum: the sum of the accumulation over
   * the voxels it crosses. */
  enum class VoteMeasure : std::uint8_t
  {
    Maximum,
    Sum
  };
};

inline std::ostream &
operator<<(std::ostream & os, const NormalOrientationVoteFilterEnums::VoteMeasure value)
{
  return os << (value == NormalOrientationVoteFilterEnums::VoteMeasure::Maximum ? "Maximum" : "Sum");
}

/** \class NormalOrientationVoteFilter
 * \brief Automatic orientation: flips each normal towards the side where the
 * rays meet.
 *
 * Inputs: oriented points whose normals have an arbitrary sign, and the
 * accumulation image made from them with NormalAccumulationImageFilter's
 * Bidirectional on and the same AccumulationDistance. Every point traces its
 * ray along +n and along -n (NormalRayGeometry, DigitalRayTraversal: the
 * accumulation filter's rays) and scores each by the sum of the accumulation
 * over the voxels it crosses (VoteMeasure Sum, default) or by the largest
 * value (Maximum, the reference's rule for point clouds). Inside a tube the
 * rays of the whole section converge; outside they diverge. The point's
 * margin is score(+n) - score(-n) (METHOD.md, "Orientation").
 *
 * Consensus: a face normal of a noisy scan can lie near the tangent plane,
 * where its own two rays barely differ. Orientation varies slowly along a
 * surface, so each point i then decides on the sum over the points j within
 * ConsensusRadius (itself included) of (n_i . n_j) x margin_j, where the
 * normals are taken as given. If that is strictly negative the normal is
 * flipped. ConsensusRadius 0 is the plain per-point vote. Measured on the
 * Y-branch and cylinder phantoms with vertex noise of 0.3 edge lengths
 * (spacing = mean edge length, r_max = 2 mm), faces right: Maximum alone
 * 76-97%, Sum alone 90-98%, Sum with the default consensus 98.8-99.2%
 * (Maximum 98.6-99.2%) and 99.7-99.9% of the faces more than 15 degrees off
 * the tangent plane, whatever the input winding; 100% on clean meshes.
 *
 * Patches: with PatchIds set (one label per point, e.g. the winding patches
 * of MeshToOrientedPointsFilter), the points of one label decide together,
 * on the sum of their (consensus) margins, summed in point order; a patch
 * whose sum is zero leaves each of its points to its own margin. This
 * suits a mesh whose faces are wound consistently but unknown either way:
 * the large, well-voting parts carry the thin or sparsely sampled ones, where
 * the rays barely meet (a neuron mesh with 2-3 vertices around its thinnest
 * neurites). A face folded by vertex noise keeps its winding's sign here,
 * where the per-point vote may turn it; the normal smoothing that follows
 * realigns it either way (itkNormalOrientationVoteFilterTest,
 * WindingPatchesDecideTogether: 100% inward after smoothing).
 *
 * The output is a new point set: the same points, the oriented normals; the
 * input is not modified. GetNumberOfFlippedNormals() counts the flips,
 * GetNumberOfTies() the points kept on a zero margin (zero normals
 * included), GetMargins()[i] is the margin point i decided on (negative:
 * flipped). Rays and sums run in parallel, each point writing its own slot
 * and summing in a fixed order, so the output is bit-identical for any number
 * of work units.
 *
 * Wiring by hand (OrientNormals() does exactly this):
 * \code
 *   auto acc = NormalAccumulationImageFilter<PointSet>::New();
 *   acc->SetInput(rawPoints);          // e.g. MeshToOrientedPointsFilter, smoothing 0
 *   acc->SetMaximumRadius(rMax);       // mm
 *   acc->SetSpacing(spacing);          // e.g. the mean edge length
 *   acc->BidirectionalOn();
 *   auto vote = NormalOrientationVoteFilter<PointSet>::New();
 *   vote->SetInput(rawPoints);
 *   vote->SetAccumulationImage(acc->GetOutput());
 *   vote->SetMaximumRadius(rMax);      // same ray length as the accumulation
 *   vote->Update();                    // vote->GetOutput(): inward normals
 * \endcode
 * Then smooth the oriented normals (OrientedPointSetNormalSmoothingFilter)
 * and accumulate again, one way, for the confidence vote.
 *
 * \sa NormalAccumulationImageFilter, AccumulationConfidenceImageFilter
 * \ingroup TubeVoteCore
 */
template <typename TPointSet = OrientedPointSet3, typename TAccumulationImage = Image<uint32_t, 3>>
class ITK_TEMPLATE_EXPORT NormalOrientationVoteFilter : public MeshSource<TPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(NormalOrientationVoteFilter);

  using Self = NormalOrientationVoteFilter;
  using Superclass = MeshSource<TPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(NormalOrientationVoteFilter, MeshSource);

  static constexpr unsigned int ImageDimension = TAccumulationImage::ImageDimension;

  using PointSetType = TPointSet;
  using PointSetPointer = typename PointSetType::Pointer;
  using NormalType = typename PointSetType::PixelType;
  using AccumulationImageType = TAccumulationImage;
  using SpacingType = typename AccumulationImageType::SpacingType;
  using VoteMeasureEnum = NormalOrientationVoteFilterEnums::VoteMeasure;

  static_assert(PointSetType::PointDimension == ImageDimension, "Points and image must have the same dimension");

  using Superclass::SetInput;
  /** The oriented points, normals of arbitrary sign (input 0). */
  void
  SetInput(const PointSetType * points);
  const PointSetType *
  GetInput() const;
  /** The bidirectional accumulation of those points (input 1). */
  void
  SetAccumulationImage(const AccumulationImageType * image);
  const AccumulationImageType *
  GetAccumulationImage() const;

  /** Largest tube radius r_max, mm. Default 0 (unset). */
  itkSetMacro(MaximumRadius, double);
  itkGetConstMacro(MaximumRadius, double);
  /** Ray length d_acc, mm; must match the accumulation. Default 0: 1.2 x
   * MaximumRadius. */
  itkSetMacro(AccumulationDistance, double);
  itkGetConstMacro(AccumulationDistance, double);
  double
  GetEffectiveAccumulationDistance() const
  {
    return m_AccumulationDistance > 0.0 ? m_AccumulationDistance : 1.2 * m_MaximumRadius;
  }

  /** Score of a ray. Default Sum (measured better than Maximum on noisy
   * phantoms; see the class comment). */
  itkSetEnumMacro(VoteMeasure, VoteMeasureEnum);
  itkGetEnumMacro(VoteMeasure, VoteMeasureEnum);

  /** Radius (mm) of the neighbourhood whose margins each point sums before
   * deciding (see the class comment). Negative (default -1): automatic, 2 x
   * the largest spacing of the accumulation image. Zero: off, every point
   * decides on its own two rays. */
  itkSetMacro(ConsensusRadius, double);
  itkGetConstMacro(ConsensusRadius, double);

  /** One label per input point: points of one label are oriented together
   * (see the class comment). Default empty: every point decides alone. */
  void
  SetPatchIds(const std::vector<IdentifierType> & ids)
  {
    if (ids != m_PatchIds)
    {
      m_PatchIds = ids;
      this->Modified();
    }
  }
  const std::vector<IdentifierType> &
  GetPatchIds() const
  {
    return m_PatchIds;
  }

  /** Results of the last update. */
  /** Consensus radius actually used, mm (0: off). */
  itkGetConstMacro(EffectiveConsensusRadius, double);
  itkGetConstMacro(NumberOfFlippedNormals, SizeValueType);
  itkGetConstMacro(NumberOfTies, SizeValueType);
  /** Per input point: the margin it decided on (see the class comment). */
  const std::vector<double> &
  GetMargins() const
  {
    return m_Margins;
  }

  /** One call: bidirectional accumulation of points on an automatic grid of
   * the given spacing (mm) with rays of 1.2 x maximumRadius (mm), then the
   * vote. Returns the oriented points; flipped, if given, receives the number
   * of flipped normals. */
  static PointSetPointer
  OrientNormals(const PointSetType * points,
                double               maximumRadius,
                const SpacingType &  spacing,
                SizeValueType *      flipped = nullptr);

protected:
  NormalOrientationVoteFilter();
  ~NormalOrientationVoteFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  void
  VerifyPreconditions() ITKv5_CONST override;
  /** The output is a point set: nothing to copy. */
  void
  GenerateOutputInformation() override
  {}
  void
  GenerateData() override;

private:
  double          m_MaximumRadius{ 0.0 };
  double          m_AccumulationDistance{ 0.0 };
  VoteMeasureEnum m_VoteMeasure{ VoteMeasureEnum::Sum };
  double          m_ConsensusRadius{ -1.0 };
  std::vector<IdentifierType> m_PatchIds;

  SizeValueType       m_NumberOfFlippedNormals{ 0 };
  SizeValueType       m_NumberOfTies{ 0 };
  double              m_EffectiveConsensusRadius{ 0.0 };
  std::vector<double> m_Margins;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkNormalOrientationVoteFilter.hxx"
#endif

#endif
