/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvTriangleMesh_h
#define tvTriangleMesh_h

#include "itkMesh.h"
#include "tvTubeTree.h"

#include <array>
#include <cstdint>
#include <vector>

namespace tubevote
{
namespace testing
{
/** A plain triangle soup with shared vertices (mm). faces[f] holds three
 * vertex indices; the face normal is (v1 - v0) x (v2 - v0). */
struct TriangleMesh
{
  std::vector<itk::Point<double, 3>>       vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/** Options of MakeTubeMesh. Lengths in mm. */
struct MeshOptions
{
  /** Target edge length (mm): ring spacing along the axis and vertex spacing
   * around the rings. Default 0.5 mm. Must be > 0. */
  double EdgeLength{ 0.5 };
  /** Drop the faces whose outward normal n_out has n_out . ViewDirection <= 0
   * (ViewDirection points from the object towards the scanner). Default off,
   * view +y. */
  bool    OneSided{ false };
  Vector3 ViewDirection{ TubeTree::MakeVector(0.0, 1.0, 0.0) };
  /** NumberOfHoles discs of HoleRadius (mm) around centres drawn among the
   * face centroids left after the one-sided cut; faces whose centroid is in a
   * disc are removed. Default none, 2 mm. */
  std::size_t NumberOfHoles{ 0 };
  double      HoleRadius{ 2.0 };
  /** Isotropic Gaussian noise added to every vertex (sigma per coordinate,
   * mm), after the faces are chosen. Default none. */
  double VertexNoiseSigma{ 0.0 };
  /** Seed of the std::mt19937 for holes and noise. Default 0. */
  std::uint32_t Seed{ 0 };
  /** Add the uncovered part of a UV sphere at every node where branches meet
   * (the outside of a bifurcation). Default on. */
  bool FillJunctions{ true };
  /** Close free ends with the end-ball hemispheres. Default off (open ends). */
  bool Caps{ false };
};

/** \brief A tessellated canal surface of a TubeTree.
 *
 * Each branch is a tube of rings of vertices along the axis (on the envelope
 * of the balls, so a cone is a true cone), quads split in two triangles,
 * wound counter-clockwise seen from OUTSIDE (outward normals). A closed branch
 * closes on itself. Faces whose centroid lies strictly inside another branch
 * are removed (union semantics); then the one-sided cut and holes; unused
 * vertices are dropped, then the vertices get noise. The result is a soup at
 * junctions (tubes are not stitched), which is what a scan would give.
 * Deterministic for a given seed. Throws std::invalid_argument on bad options
 * or an empty tree.
 */
TriangleMesh
MakeTubeMesh(const TubeTree & tree, const MeshOptions & options = MeshOptions());

/** The usual ITK mesh: float points, one itk::TriangleCell per face, same
 * ids and winding. */
using ITKMeshType = itk::Mesh<float, 3>;
ITKMeshType::Pointer
ToITKMesh(const TriangleMesh & mesh);

/** Reverses the winding of every face (swaps its 2nd and 3rd vertex). */
void
FlipAllFaces(TriangleMesh & mesh);

/** Reverses round(fraction * #faces) faces chosen at random (without
 * repetition) with the given seed; returns how many were flipped and, if
 * `flipped` is given, marks them. fraction must be in [0, 1]. */
std::size_t
FlipRandomFaces(TriangleMesh & mesh, double fraction, std::uint32_t seed, std::vector<bool> * flipped = nullptr);

/** Mean length of the mesh's distinct (undirected) edges, mm; 0 if none. */
double
MeanEdgeLength(const TriangleMesh & mesh);

/** Unit normal (v1 - v0) x (v2 - v0) of a face (zero for a degenerate face),
 * and its centroid. */
Vector3
FaceNormal(const TriangleMesh & mesh, std::size_t face);
Point3
FaceCentroid(const TriangleMesh & mesh, std::size_t face);

} // namespace testing
} // namespace tubevote

#endif
