/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMeshToOrientedPointsFilter_h
#define itkMeshToOrientedPointsFilter_h

#include "itkMeshSource.h"
#include "itkOrientedPointSet.h"

#include <cstdint>
#include <ostream>
#include <vector>

namespace itk
{
/** \brief Enums of MeshToOrientedPointsFilter.
 * \ingroup TubeVoteSources */
class MeshToOrientedPointsFilterEnums
{
public:
  /** How the input faces are wound.
   * Outward: counter-clockwise seen from outside (the usual convention), so
   *          the inward normal is -(v1-v0)x(v2-v0).
   * Inward:  the opposite winding; the inward normal is +(v1-v0)x(v2-v0). */
  enum class Orientation : std::uint8_t
  {
    Outward,
    Inward
  };
};

inline std::ostream &
operator<<(std::ostream & os, const MeshToOrientedPointsFilterEnums::Orientation value)
{
  return os << (value == MeshToOrientedPointsFilterEnums::Orientation::Outward ? "Outward" : "Inward");
}

/** \class MeshToOrientedPointsFilter
 * \brief One oriented point per face of a surface mesh: the face centroid and
 * its unit normal pointing into the object, optionally smoothed.
 *
 * Triangle, quadrilateral and polygon cells are used; other cells (lines,
 * vertices, volumes) are skipped and counted in GetNumberOfSkippedCells().
 * A polygon is fan-triangulated from its first vertex: its sample is the
 * area-weighted centroid of the fan, its normal and area come from the fan's
 * vector area. A face is degenerate, skipped and counted in
 * GetNumberOfDegenerateFaces(), when it has fewer than three vertices, a
 * repeated vertex id, a non-finite normal, or an area not larger than
 * RelativeAreaTolerance times the mean face area.
 *
 * Noisy normals are the main source of spurious confident votes (Kerautret et
 * al., ICPR 2016; see METHOD.md, "Noisy normals"), so by default every normal
 * is replaced by the area-weighted mean of the oriented normals of all faces
 * whose centroids lie within NormalSmoothingRadius of its centroid, then
 * renormalised. Neighbours come from cubic cells of the radius' size
 * (CellNeighbourhood) and are summed in the cells' fixed order, so the output
 * is bit-identical for any number of work units.
 * The loop is the one of OrientedPointSetNormalSmoothingFilter. When the
 * winding is unknown, set NormalSmoothingRadius to 0, orient the raw normals
 * with NormalOrientationVoteFilter, then smooth them with that filter.
 *
 * Default radius, by measurement (itkNoisyNormalsTest,
 * DISABLED_MeasureMeshSmoothingRadius; Documentation/Method.md, "Robust
 * normals"): one-sided Y-branch (r = 1.5-2 mm) and cylinder (r = 2 mm)
 * meshes, edge 0.5 mm, vertex noise 0.3 edge, grid 0.3 mm; fraction of the
 * confident voxels within r/2 of the axis (Y / cylinder): raw 0.35 / 0.32,
 * 1 edge 0.99 / 0.98, 1.5 edges 0.99 / 0.99, 2 edges 0.97 / 1.00, 3 edges
 * 0.79 / 1.00, 4 edges 0.31 / 0.83. From noise 0.1 to 0.4, one-sided or
 * full, 2 edges keeps >= 0.95 and graph precision / recall >= 0.92. Larger
 * radii tilt the normals of a one-sided scan near its rim towards the
 * scanner: keep the radius below about 0.7 x the smallest tube radius.
 *
 * Face sampling: a face casts one ray from its centroid (the paper), unless
 * MaximumSampleSpacing (mm) is set and the face is larger. Each fan triangle
 * whose longest edge exceeds it is then cut into k x k congruent
 * sub-triangles, k = ceil(longest edge / spacing) (at most
 * MaximumSubdivisions), and each sub-triangle's centroid is a sample with
 * the face's normal. This samples the same planar faces more densely. On a
 * grid much finer than the mesh it matters: few rays meet in each voxel, the
 * accumulation ties all along the rays, and the confident votes land near
 * the surface. (Hemibrain neuron crop, median edge 66 units, grid 14: recall
 * 0.42 with one ray per face, 0.70 with k = 2.)
 *
 * Per output point i, GetFaceIds()[i] is the id of its cell and
 * GetFaceAreas()[i] its area (mm^2; a sample's sub-triangle area). GetMeanEdgeLength() is the mean length
 * of the face edges of the kept faces, each face counting its own edges (an
 * interior edge of a manifold mesh counts twice, a border edge once).
 *
 * Winding patches (with ComputeWindingPatches on): GetWindingPatchIds()[i]
 * labels the consistently wound patch of output point i. Two kept faces are in one patch when a chain of
 * faces joins them in which each pair of neighbours shares an edge used by
 * no other face and traverses it in opposite directions. One sign is right
 * for a whole patch, so NormalOrientationVoteFilter can decide once per patch
 * (its PatchIds): a scan whose triangles are wound consistently, either way,
 * is then oriented as one piece, and the vote's errors on thin or sparsely
 * sampled parts no longer flip single faces. Faces flipped at random, edges
 * shared by three or more faces, and degenerate faces break patches. Labels
 * run 0, 1, ... in the order of each patch's first output point.
 *
 * \pre The mesh has points and cells, and every coordinate is finite.
 *
 * \sa PointCloudNormalEstimationFilter, SegmentationToOrientedPointsFilter,
 *     OrientedPointSetNormalSmoothingFilter
 * \ingroup TubeVoteSources
 */
template <typename TInputMesh, typename TOutputPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT MeshToOrientedPointsFilter : public MeshSource<TOutputPointSet>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(MeshToOrientedPointsFilter);

  using Self = MeshToOrientedPointsFilter;
  using Superclass = MeshSource<TOutputPointSet>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(MeshToOrientedPointsFilter, MeshSource);

  using InputMeshType = TInputMesh;
  using OutputPointSetType = TOutputPointSet;
  using OutputPointType = typename OutputPointSetType::PointType;
  using OutputNormalType = typename OutputPointSetType::PixelType;
  using OrientationEnum = MeshToOrientedPointsFilterEnums::Orientation;

  static_assert(TInputMesh::PointDimension == 3, "MeshToOrientedPointsFilter needs a 3D mesh.");
  static_assert(TOutputPointSet::PointDimension == 3, "MeshToOrientedPointsFilter needs a 3D point set.");

  void
  SetInput(const InputMeshType * mesh);
  const InputMeshType *
  GetInput() const;

  /** Winding of the input faces. Default: Outward. */
  itkSetEnumMacro(Orientation, OrientationEnum);
  itkGetEnumMacro(Orientation, OrientationEnum);

  /** Radius (mm) of the area-weighted normal smoothing, around each face
   * centroid. Negative (default -1): automatic, 2 x GetMeanEdgeLength().
   * Zero: no smoothing, the raw face normals are output. */
  itkSetMacro(NormalSmoothingRadius, double);
  itkGetConstMacro(NormalSmoothingRadius, double);

  /** Largest distance between ray samples on a face (mm; see the class
   * comment). Default 0: one sample per face, at its centroid. Negative:
   * automatic, 2 x GetMeanEdgeLength() (only faces much larger than the
   * typical one are split). */
  itkSetMacro(MaximumSampleSpacing, double);
  itkGetConstMacro(MaximumSampleSpacing, double);
  /** Cap on k, the subdivisions per edge of one triangle (k^2 samples).
   * Default 16. */
  itkSetMacro(MaximumSubdivisions, SizeValueType);
  itkGetConstMacro(MaximumSubdivisions, SizeValueType);
  /** Largest number of output points the sampling may make; more throws
   * before anything is allocated (a tiny spacing on a big mesh). Default 0:
   * no limit. */
  itkSetMacro(MaximumNumberOfSamples, SizeValueType);
  itkGetConstMacro(MaximumNumberOfSamples, SizeValueType);
  /** Faces sampled more than once in the last update, and the spacing used
   * (mm; 0: off). */
  itkGetConstMacro(NumberOfSampledFaces, SizeValueType);
  itkGetConstMacro(EffectiveSampleSpacing, double);

  /** A face whose area is at most this fraction of the mean face area is
   * degenerate. Default: 1e-6 (dimensionless). */
  itkSetMacro(RelativeAreaTolerance, double);
  itkGetConstMacro(RelativeAreaTolerance, double);

  /** Results of the last update. */
  itkGetConstMacro(NumberOfDegenerateFaces, SizeValueType);
  itkGetConstMacro(NumberOfSkippedCells, SizeValueType);
  /** Mean face-edge length of the kept faces (mm). */
  itkGetConstMacro(MeanEdgeLength, double);
  /** Smoothing radius actually used (mm; 0 when smoothing was off). */
  itkGetConstMacro(EffectiveNormalSmoothingRadius, double);
  const std::vector<IdentifierType> &
  GetFaceIds() const
  {
    return m_FaceIds;
  }
  const std::vector<double> &
  GetFaceAreas() const
  {
    return m_FaceAreas;
  }
  /** Label the winding patches (a sort of the face edges). Default off. */
  itkSetMacro(ComputeWindingPatches, bool);
  itkGetConstMacro(ComputeWindingPatches, bool);
  itkBooleanMacro(ComputeWindingPatches);
  /** Per output point, its winding patch (see the class comment); empty
   * unless ComputeWindingPatches is on. */
  const std::vector<IdentifierType> &
  GetWindingPatchIds() const
  {
    return m_WindingPatchIds;
  }
  itkGetConstMacro(NumberOfWindingPatches, SizeValueType);

protected:
  MeshToOrientedPointsFilter();
  ~MeshToOrientedPointsFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  /** The output is a point set: nothing to copy from the mesh. */
  void
  GenerateOutputInformation() override
  {}
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** Replaces the one-per-face arrays (centroids, normals, m_FaceIds,
   * m_FaceAreas, m_WindingPatchIds) by the samples' (see the class
   * comment); keptFaces[i] is the CSR face of entry i. */
  void
  SampleFaces(const std::vector<SizeValueType> & keptFaces,
              const std::vector<SizeValueType> & offsets,
              const double *                     vertexCoordinates, // 3 per CSR vertex
              std::vector<double> &              centroids,
              std::vector<double> &              normals);
  /** Fills m_WindingPatchIds; keptFaces[i] is the CSR face of face i. */
  void
  ComputeWindingPatches(const std::vector<SizeValueType> &  keptFaces,
                        const std::vector<SizeValueType> &  offsets,
                        const std::vector<IdentifierType> & vertexIds);

  OrientationEnum m_Orientation{ OrientationEnum::Outward };
  double          m_NormalSmoothingRadius{ -1.0 };
  double          m_RelativeAreaTolerance{ 1e-6 };
  double          m_MaximumSampleSpacing{ 0.0 };
  SizeValueType   m_MaximumSubdivisions{ 16 };
  bool            m_ComputeWindingPatches{ false };
  SizeValueType   m_MaximumNumberOfSamples{ 0 };

  SizeValueType               m_NumberOfDegenerateFaces{ 0 };
  SizeValueType               m_NumberOfSkippedCells{ 0 };
  double                      m_MeanEdgeLength{ 0.0 };
  double                      m_EffectiveNormalSmoothingRadius{ 0.0 };
  std::vector<IdentifierType> m_FaceIds;
  std::vector<double>         m_FaceAreas;
  std::vector<IdentifierType> m_WindingPatchIds;
  SizeValueType               m_NumberOfWindingPatches{ 0 };
  SizeValueType               m_NumberOfSampledFaces{ 0 };
  double                      m_EffectiveSampleSpacing{ 0.0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkMeshToOrientedPointsFilter.hxx"
#endif

#endif
