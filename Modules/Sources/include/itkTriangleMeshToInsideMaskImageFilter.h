/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkTriangleMeshToInsideMaskImageFilter_h
#define itkTriangleMeshToInsideMaskImageFilter_h

#include "itkImage.h"
#include "itkImageSource.h"

#include <cstdint>

namespace itk
{
/** \class TriangleMeshToInsideMaskImageFilter
 * \brief The inside of a closed surface mesh as a binary image: voxels whose
 * centre lies inside are 1, the others 0.
 *
 * The image is axis-aligned, has the given isotropic Spacing and covers the
 * mesh's bounding box plus Margin voxels on every side; its first voxel
 * centre is the box's corner less the margin. Triangle, quadrilateral and
 * polygon cells are used (polygons fan-triangulated); other cells are
 * ignored.
 *
 * Method: ray parity along x. Every row of voxel centres (fixed y and z)
 * collects the x at which it crosses the faces; a voxel is inside when an
 * odd number of crossings lie before its centre. A row through an edge or a
 * vertex is decided by simulation of simplicity (the row is shifted by an
 * infinitesimal (0, e, e^2) in y and z): each edge's side test is computed
 * once from its two end points in vertex-id order, so the two faces of an
 * edge never both claim, or both miss, a row, and a closed surface gives an
 * even number of crossings on every row. A row with an odd number (the
 * surface has holes along it) is left empty and counted in
 * GetNumberOfOddRows(): a surface with holes gives no reliable inside, so the
 * caller should only use the mask of a closed surface (IsClosed(), below).
 *
 * ITK's TriangleMeshToBinaryImageFilter does the same job per slice, with
 * polygon scan conversion, on one thread: 0.5 s for the 173 k-face
 * marching-cubes surface of a vessel-tree phantom on a 30 M-voxel grid,
 * against about 0.05 s here on 2 threads, where the mask is made on every
 * closed-mesh run; so the rows are written here.
 *
 * The result does not depend on the number of work units: the crossings of
 * each row are sorted before the fill.
 *
 * \ingroup TubeVoteSources
 */
template <typename TInputMesh, typename TOutputImage = Image<unsigned char, 3>>
class ITK_TEMPLATE_EXPORT TriangleMeshToInsideMaskImageFilter : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TriangleMeshToInsideMaskImageFilter);

  using Self = TriangleMeshToInsideMaskImageFilter;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(TriangleMeshToInsideMaskImageFilter, ImageSource);

  using InputMeshType = TInputMesh;
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename OutputImageType::PixelType;
  static_assert(TInputMesh::PointDimension == 3 && TOutputImage::ImageDimension == 3, "3D meshes and images only");

  void
  SetInput(const InputMeshType * mesh);
  const InputMeshType *
  GetInput() const;

  /** Voxel size (mm), the same along every axis. No default: must be > 0. */
  itkSetMacro(Spacing, double);
  itkGetConstMacro(Spacing, double);

  /** Empty voxels added around the mesh's bounding box. Default 1. */
  itkSetMacro(Margin, SizeValueType);
  itkGetConstMacro(Margin, SizeValueType);

  /** Largest number of voxels allowed (the caller's memory budget). Default:
   * 2^40. A larger image is refused in VerifyPreconditions. */
  itkSetMacro(MaximumNumberOfVoxels, SizeValueType);
  itkGetConstMacro(MaximumNumberOfVoxels, SizeValueType);

  /** Rows left empty because they cross the surface an odd number of times. */
  itkGetConstMacro(NumberOfOddRows, SizeValueType);

  /** The image's size for the current input and Spacing (before Update). */
  typename OutputImageType::SizeType
  ComputeOutputSize() const;

  /** Whether every edge of the surface is shared by an even number of faces
   * (a closed surface, possibly with several components or non-manifold
   * edges), tested by XOR-ing a 64-bit hash of every face edge: an edge used
   * twice cancels. A surface with a border (a hole, an open end) leaves the
   * hashes of its border edges, whose XOR is nonzero but with a chance of
   * 2^-64. Linear in the faces, no allocation. */
  static bool
  IsClosed(const InputMeshType * mesh);

protected:
  TriangleMeshToInsideMaskImageFilter();
  ~TriangleMeshToInsideMaskImageFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateOutputInformation() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  void
  ComputeBounds(double lower[3], double upper[3]) const;

  double        m_Spacing{ 0.0 };
  SizeValueType m_Margin{ 1 };
  SizeValueType m_MaximumNumberOfVoxels{ SizeValueType{ 1 } << 40 };
  SizeValueType m_NumberOfOddRows{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTriangleMeshToInsideMaskImageFilter.hxx"
#endif

#endif
