/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkOrientedPointSetNormalSmoothingFilter_h
#define itkOrientedPointSetNormalSmoothingFilter_h

#include "itkMeshSource.h"
#include "itkMultiThreaderBase.h"
#include "itkOrientedPointSet.h"

#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** The normal-smoothing loop shared by OrientedPointSetNormalSmoothingFilter
 * and MeshToOrientedPointsFilter.
 *
 * coordinates: #P by 3 (flat, mm); normals: #P by 3 (flat, unit or zero);
 * weights: #P, or empty for all 1. Writes into smoothed (#P by 3) the
 * renormalised weighted sum of the normals of all points closer than radius
 * (mm, > 0) to each point, the point itself included. Neighbours are summed in
 * the order the KD-tree returns them, which depends only on the points (the
 * tree is built the same way every time), so the result does not depend on
 * the number of work units. (Sorting them by id, as before, cost two thirds
 * of the time when a ball holds hundreds of points: a 1M-face mesh 4.5 times
 * finer than the grid, 12.0 s -> 4.3 s.) Where the sum cancels (norm <= 1e-12 x own weight,
 * e.g. both sides of a thin sheet) the input normal is kept. threader may be
 * null (serial). With a filter, its AbortGenerateData is polled between
 * blocks of points, and the function throws ProcessAborted once it is set. */
inline void
SmoothNormalsWithinRadius(const std::vector<double> & coordinates,
                          const std::vector<double> & normals,
                          const std::vector<double> & weights,
                          double                      radius,
                          MultiThreaderBase *         threader,
                          std::vector<double> &       smoothed,
                          const ProcessObject *       filter = nullptr);
} // namespace TubeVoteDetail

/** \class OrientedPointSetNormalSmoothingFilter
 * \brief Replaces every normal of an oriented point set by the weighted mean
 * of the unit normals of its neighbours within a radius, renormalised.
 *
 * Noisy normals are the main source of spurious confident votes (METHOD.md,
 * "Noisy normals"): averaging each face normal over about two mean edge
 * lengths restores the centerline. Averaging only makes sense once the
 * normals agree in sign, so with the automatic orientation the order is: raw
 * face normals (MeshToOrientedPointsFilter with NormalSmoothingRadius 0) ->
 * NormalOrientationVoteFilter -> this filter (radius 2 x GetMeanEdgeLength(),
 * weights GetFaceAreas()).
 *
 * Neighbours come from cubic cells of the radius' size (CellNeighbourhood,
 * which says why not a k-d tree) and are summed in the cells' fixed order;
 * every point writes only its own normal, so the output is bit-identical for
 * any number of work units. The points are copied
 * unchanged, and the input is never modified. A zero normal (a point that
 * casts no ray) stays zero and adds nothing to its neighbours.
 *
 * Parameters: NormalSmoothingRadius (mm, default 0 = pass-through: the
 * normals are copied); optional per-point Weights (default all 1; e.g. face
 * areas, mm^2), finite and non-negative, one per point.
 *
 * \sa MeshToOrientedPointsFilter, NormalOrientationVoteFilter
 * \ingroup TubeVoteSources
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT OrientedPointSetNormalSmoothingFilter : public MeshSource<TPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(OrientedPointSetNormalSmoothingFilter);

  using Self = OrientedPointSetNormalSmoothingFilter;
  using Superclass = MeshSource<TPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(OrientedPointSetNormalSmoothingFilter, MeshSource);

  using PointSetType = TPointSet;
  using PointType = typename PointSetType::PointType;
  using NormalType = typename PointSetType::PixelType;

  static_assert(TPointSet::PointDimension == 3, "OrientedPointSetNormalSmoothingFilter needs a 3D point set.");

  using Superclass::SetInput;
  /** The oriented points (normals as point data). */
  void
  SetInput(const PointSetType * points);
  const PointSetType *
  GetInput() const;

  /** Smoothing radius around each point, mm. Default 0: pass-through. */
  itkSetMacro(NormalSmoothingRadius, double);
  itkGetConstMacro(NormalSmoothingRadius, double);

  /** Per-point weights, one per input point (e.g. face areas, mm^2). Default
   * empty: all 1. */
  void
  SetWeights(const std::vector<double> & weights)
  {
    m_Weights = weights;
    this->Modified();
  }
  const std::vector<double> &
  GetWeights() const
  {
    return m_Weights;
  }

protected:
  OrientedPointSetNormalSmoothingFilter();
  ~OrientedPointSetNormalSmoothingFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  /** The output is a point set: nothing to copy. */
  void
  GenerateOutputInformation() override
  {}
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double              m_NormalSmoothingRadius{ 0.0 };
  std::vector<double> m_Weights;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkOrientedPointSetNormalSmoothingFilter.hxx"
#endif

#endif
