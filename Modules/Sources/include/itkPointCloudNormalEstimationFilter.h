/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkPointCloudNormalEstimationFilter_h
#define itkPointCloudNormalEstimationFilter_h

#include "itkMeshSource.h"
#include "itkOrientedPointSet.h"

#include <type_traits>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** True when a point-set pixel type is a 3-component vector (Vector,
 * CovariantVector, FixedArray-like with a static Dimension of 3). */
template <typename T, typename = void>
struct IsThreeVector : std::false_type
{};
template <typename T>
struct IsThreeVector<T, std::void_t<decltype(T::Dimension), decltype(std::declval<const T &>()[0])>>
  : std::integral_constant<bool, T::Dimension == 3>
{};
} // namespace TubeVoteDetail

/** \class PointCloudNormalEstimationFilter
 * \brief Unit normals of a point cloud by principal component analysis of
 * each point's neighbourhood.
 *
 * For every input point the neighbourhood is its NumberOfNeighbors nearest
 * points (itself included), or, when NeighborhoodRadius > 0, every point
 * within that radius. The normal is the eigenvector of the smallest eigenvalue
 * of the neighbourhood covariance (itk::SymmetricEigenAnalysis); the output
 * point is the input point. Neighbours come from a nanoflann KD-tree; each
 * point writes its own slot, so the output is identical for any number of
 * work units. A point whose neighbourhood has fewer than three points, or is
 * collinear or coincident (middle eigenvalue <= 1e-8 x largest), is skipped
 * and counted in GetNumberOfSkippedPoints(); GetPointIds()[i] is the input id
 * of output point i.
 *
 * The sign of a PCA normal is arbitrary. When the input pixel type is a
 * 3-vector and every point carries one (UseInputNormals, default on), each
 * normal is flipped to agree with the given one, so a given inward normal
 * stays inward. Otherwise the sign is made deterministic only: the
 * largest-magnitude component is positive. Such normals are not yet
 * oriented into the object; the accumulation-vote orientation of the Core
 * module (compare the accumulation met along +n and -n) fixes the sign.
 *
 * Default neighbourhood, by measurement (itkNoisyNormalsTest,
 * DISABLED_MeasurePointCloudNeighbourhood; Documentation/Method.md, "Robust
 * normals"): one-sided clouds of the Y-branch and the cylinder sampled every
 * 0.5 mm with position noise 0.1 / 0.2 / 0.3 x the spacing, normals oriented
 * by the automatic vote, grid = mean nearest-neighbour spacing (0.37-0.44 mm).
 * Mean angular error (degrees) and confident voxels near the axis, worst of
 * the six cases: k = 8: 5.4-14.1 deg, 0.91; k = 16: 5.0-10.3 deg, 0.94;
 * k = 32: 8.1-13.4 deg, 0.67; radius 1 x spacing: 20-44 deg, 0.0 (too few
 * points); 2 x spacing: 4.9-20.7 deg, 0.70 (noise shrinks the spacing, so
 * the ball empties); 3 x spacing: 5.0-9.8 deg, 0.94. k = 16 is within 1.2
 * degrees of the best choice in every case and shares the best worst case
 * with 3 x spacing; a count adapts to the local density by itself where a
 * radius needs the spacing, so k = 16 is the default (and the CLI's, unless
 * --normal-smoothing gives a radius).
 *
 * \sa MeshToOrientedPointsFilter, SegmentationToOrientedPointsFilter
 * \ingroup TubeVoteSources
 */
template <typename TInputPointSet, typename TOutputPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT PointCloudNormalEstimationFilter : public MeshSource<TOutputPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PointCloudNormalEstimationFilter);

  using Self = PointCloudNormalEstimationFilter;
  using Superclass = MeshSource<TOutputPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(PointCloudNormalEstimationFilter, MeshSource);

  using InputPointSetType = TInputPointSet;
  using InputPixelType = typename InputPointSetType::PixelType;
  using OutputPointSetType = TOutputPointSet;
  using OutputPointType = typename OutputPointSetType::PointType;
  using OutputNormalType = typename OutputPointSetType::PixelType;

  static_assert(TInputPointSet::PointDimension == 3, "PointCloudNormalEstimationFilter needs 3D points.");
  static_assert(TOutputPointSet::PointDimension == 3, "PointCloudNormalEstimationFilter needs a 3D point set.");

  /** Whether the input pixel type can carry orientation hints. */
  static constexpr bool InputHasVectorPixels = TubeVoteDetail::IsThreeVector<InputPixelType>::value;

  void
  SetInput(const InputPointSetType * points);
  const InputPointSetType *
  GetInput() const;

  /** Neighbourhood size k (points, the query point included), used when
   * NeighborhoodRadius is 0. Default: 16; at least 3. */
  itkSetMacro(NumberOfNeighbors, unsigned int);
  itkGetConstMacro(NumberOfNeighbors, unsigned int);

  /** Neighbourhood radius (mm). Default: 0, meaning the k nearest neighbours
   * are used instead. */
  itkSetMacro(NeighborhoodRadius, double);
  itkGetConstMacro(NeighborhoodRadius, double);

  /** Orient each normal to agree with the input point data when the input
   * carries a 3-vector for every point. Default: true. */
  itkSetMacro(UseInputNormals, bool);
  itkGetConstMacro(UseInputNormals, bool);
  itkBooleanMacro(UseInputNormals);

  /** Results of the last update. */
  itkGetConstMacro(NumberOfSkippedPoints, SizeValueType);
  /** The median, over the points given a normal, of the RMS distance of a
   * point's neighbours to their least-squares plane (same unit as the
   * points): the roughness of the sampled surface, its noise on a smooth
   * one. */
  itkGetConstMacro(MedianPlaneResidual, double);
  /** True when the last update oriented the normals by the input normals. */
  itkGetConstMacro(OrientedByInputNormals, bool);
  const std::vector<IdentifierType> &
  GetPointIds() const
  {
    return m_PointIds;
  }

protected:
  PointCloudNormalEstimationFilter();
  ~PointCloudNormalEstimationFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  /** The output information is not copied from the input. */
  void
  GenerateOutputInformation() override
  {}
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  unsigned int m_NumberOfNeighbors{ 16 };
  double       m_NeighborhoodRadius{ 0.0 };
  bool         m_UseInputNormals{ true };

  SizeValueType               m_NumberOfSkippedPoints{ 0 };
  double                      m_MedianPlaneResidual{ 0.0 };
  bool                        m_OrientedByInputNormals{ false };
  std::vector<IdentifierType> m_PointIds;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkPointCloudNormalEstimationFilter.hxx"
#endif

#endif
