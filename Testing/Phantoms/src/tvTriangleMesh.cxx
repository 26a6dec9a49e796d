/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvTriangleMesh.h"

#include "itkTriangleCell.h"
#include "tvRandom.h"
#include "tvTubeRings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace tubevote
{
namespace testing
{
namespace
{
using Face = std::array<std::uint32_t, 3>;

void
CheckOptions(const TubeTree & tree, const MeshOptions & o)
{
  std::ostringstream os;
  if (tree.GetNumberOfBranches() == 0)
  {
    os << "MakeTubeMesh: the tube tree is empty";
  }
  else if (!(o.EdgeLength > 0.0) || !std::isfinite(o.EdgeLength))
  {
    os << "MakeTubeMesh: EdgeLength must be positive (got " << o.EdgeLength << ")";
  }
  else if (o.OneSided && !(o.ViewDirection.GetNorm() > 0.0))
  {
    os << "MakeTubeMesh: ViewDirection must be non-zero when OneSided";
  }
  else if (o.VertexNoiseSigma < 0.0 || o.HoleRadius < 0.0)
  {
    os << "MakeTubeMesh: VertexNoiseSigma and HoleRadius must be >= 0 (got " << o.VertexNoiseSigma << ", "
       << o.HoleRadius << ")";
  }
  else
  {
    return;
  }
  throw std::invalid_argument(os.str());
}

/** Appends a UV sphere about c, outward wound; returns the first face index. */
void
AppendSphere(TriangleMesh & mesh, const Point3 & c, double r, double h)
{
  const auto nLat = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(detail::Pi * r / h)));
  const auto nLon = std::max<std::size_t>(8, static_cast<std::size_t>(std::ceil(2.0 * detail::Pi * r / h)));
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  auto       at = [&](double polar, double azimuth) {
    Point3 p;
    p[0] = c[0] + r * std::sin(polar) * std::cos(azimuth);
    p[1] = c[1] + r * std::sin(polar) * std::sin(azimuth);
    p[2] = c[2] + r * std::cos(polar);
    return p;
  };
  mesh.vertices.push_back(at(0.0, 0.0)); // north pole
  for (std::size_t i = 1; i < nLat; ++i)
  {
    for (std::size_t j = 0; j < nLon; ++j)
    {
      mesh.vertices.push_back(at(detail::Pi * static_cast<double>(i) / static_cast<double>(nLat),
                                 2.0 * detail::Pi * static_cast<double>(j) / static_cast<double>(nLon)));
    }
  }
  mesh.vertices.push_back(at(detail::Pi, 0.0)); // south pole
  const std::uint32_t north = base;
  const auto          south = static_cast<std::uint32_t>(mesh.vertices.size() - 1);
  auto                v = [&](std::size_t i, std::size_t j) {
    return static_cast<std::uint32_t>(base + 1 + (i - 1) * nLon + (j % nLon));
  };
  for (std::size_t j = 0; j < nLon; ++j)
  {
    mesh.faces.push_back({ north, v(1, j), v(1, j + 1) });
    for (std::size_t i = 1; i + 1 < nLat; ++i)
    {
      mesh.faces.push_back({ v(i, j), v(i + 1, j), v(i + 1, j + 1) });
      mesh.faces.push_back({ v(i, j), v(i + 1, j + 1), v(i, j + 1) });
    }
    mesh.faces.push_back({ v(nLat - 1, j), south, v(nLat - 1, j + 1) });
  }
}

/** Keeps the faces with keep[f], then drops the vertices no face uses. */
void
KeepFaces(TriangleMesh & mesh, const std::vector<bool> & keep)
{
  std::vector<Face> faces;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
  {
    if (keep[f])
    {
      faces.push_back(mesh.faces[f]);
    }
  }
  const std::uint32_t        unused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.vertices.size(), unused);
  std::vector<Point3>        vertices;
  for (auto & face : faces)
  {
    for (auto & id : face)
    {
      if (remap[id] == unused)
      {
        remap[id] = static_cast<std::uint32_t>(vertices.size());
        vertices.push_back(mesh.vertices[id]);
      }
      id = remap[id];
    }
  }
  mesh.faces.swap(faces);
  mesh.vertices.swap(vertices);
}
} // namespace

Vector3
FaceNormal(const TriangleMesh & mesh, std::size_t face)
{
  const Face &  f = mesh.faces.at(face);
  const Vector3 n = detail::Cross(mesh.vertices[f[1]] - mesh.vertices[f[0]], mesh.vertices[f[2]] - mesh.vertices[f[0]]);
  const double  norm = n.GetNorm();
  return norm > 0.0 ? Vector3(n / norm) : Vector3(0.0);
}

Point3
FaceCentroid(const TriangleMesh & mesh, std::size_t face)
{
  const Face & f = mesh.faces.at(face);
  Point3       c;
  for (unsigned d = 0; d < 3; ++d)
  {
    c[d] = (mesh.vertices[f[0]][d] + mesh.vertices[f[1]][d] + mesh.vertices[f[2]][d]) / 3.0;
  }
  return c;
}

TriangleMesh
MakeTubeMesh(const TubeTree & tree, const MeshOptions & options)
{
  CheckOptions(tree, options);
  const double h = options.EdgeLength;
  const double eps = 1e-9 * (1.0 + tree.GetMaximumRadius());
  TriangleMesh mesh;
  std::vector<bool> keep;

  for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
  {
    const std::vector<detail::Ring> rings = detail::MakeRings(tree, b, h);
    double                          circumference = 0.0;
    for (const auto & ring : rings)
    {
      circumference = std::max(circumference, 2.0 * detail::Pi * ring.Radius * std::sqrt(1.0 - ring.Slope * ring.Slope));
    }
    const auto n = std::max<std::size_t>(8, static_cast<std::size_t>(std::ceil(circumference / h)));
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (const auto & ring : rings)
    {
      for (std::size_t j = 0; j < n; ++j)
      {
        mesh.vertices.push_back(detail::RingPoint(ring, 2.0 * detail::Pi * static_cast<double>(j) / static_cast<double>(n)));
      }
    }
    const bool        closed = tree.GetBranches()[b].Closed;
    const std::size_t nRings = rings.size();
    const std::size_t nQuadRings = closed ? nRings : nRings - 1;
    auto              v = [&](std::size_t i, std::size_t j) {
      return static_cast<std::uint32_t>(base + (i % nRings) * n + (j % n));
    };
    const std::size_t firstFace = mesh.faces.size();
    for (std::size_t i = 0; i < nQuadRings; ++i)
    {
      for (std::size_t j = 0; j < n; ++j)
      {
        mesh.faces.push_back({ v(i, j), v(i, j + 1), v(i + 1, j) });
        mesh.faces.push_back({ v(i, j + 1), v(i + 1, j + 1), v(i + 1, j) });
      }
    }
    for (std::size_t f = firstFace; f < mesh.faces.size(); ++f)
    {
      keep.push_back(tree.GetNumberOfBranches() == 1 || tree.CanalDistance(FaceCentroid(mesh, f), b) >= -eps);
    }
  }

  for (const AxisNode & node : detail::SphereNodes(tree, options.FillJunctions, options.Caps))
  {
    const std::size_t firstFace = mesh.faces.size();
    AppendSphere(mesh, node.Position, node.Radius, h);
    for (std::size_t f = firstFace; f < mesh.faces.size(); ++f)
    {
      Vector3 d = FaceCentroid(mesh, f) - node.Position;
      d *= node.Radius / d.GetNorm();
      keep.push_back(tree.CanalDistance(node.Position + d) >= -eps);
    }
  }

  if (options.OneSided)
  {
    const Vector3 view = options.ViewDirection / options.ViewDirection.GetNorm();
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    {
      keep[f] = keep[f] && FaceNormal(mesh, f) * view > 0.0;
    }
  }

  RandomSource random(options.Seed);
  if (options.NumberOfHoles > 0)
  {
    std::vector<std::size_t> candidates;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    {
      if (keep[f])
      {
        candidates.push_back(f);
      }
    }
    if (!candidates.empty())
    {
      std::vector<Point3> centres;
      for (std::size_t k = 0; k < options.NumberOfHoles; ++k)
      {
        centres.push_back(FaceCentroid(mesh, candidates[random.Index(candidates.size())]));
      }
      const double r2 = options.HoleRadius * options.HoleRadius;
      for (std::size_t f : candidates)
      {
        const Point3 c = FaceCentroid(mesh, f);
        for (const auto & centre : centres)
        {
          keep[f] = keep[f] && c.SquaredEuclideanDistanceTo(centre) >= r2;
        }
      }
    }
  }

  KeepFaces(mesh, keep);

  if (options.VertexNoiseSigma > 0.0)
  {
    for (auto & p : mesh.vertices)
    {
      for (unsigned d = 0; d < 3; ++d)
      {
        p[d] += random.Normal(options.VertexNoiseSigma);
      }
    }
  }
  return mesh;
}

ITKMeshType::Pointer
ToITKMesh(const TriangleMesh & mesh)
{
  using CellType = ITKMeshType::CellType;
  using TriangleType = itk::TriangleCell<CellType>;
  auto out = ITKMeshType::New();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
  {
    ITKMeshType::PointType p;
    for (unsigned d = 0; d < 3; ++d)
    {
      p[d] = static_cast<float>(mesh.vertices[i][d]);
    }
    out->SetPoint(i, p);
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
  {
    if (std::max({ mesh.faces[f][0], mesh.faces[f][1], mesh.faces[f][2] }) >= mesh.vertices.size())
    {
      throw std::invalid_argument("ToITKMesh: a face refers to a vertex that does not exist");
    }
    ITKMeshType::CellAutoPointer cell;
    cell.TakeOwnership(new TriangleType);
    for (unsigned k = 0; k < 3; ++k)
    {
      cell->SetPointId(k, mesh.faces[f][k]);
    }
    out->SetCell(f, cell);
  }
  return out;
}

void
FlipAllFaces(TriangleMesh & mesh)
{
  for (auto & f : mesh.faces)
  {
    std::swap(f[1], f[2]);
  }
}

std::size_t
FlipRandomFaces(TriangleMesh & mesh, double fraction, std::uint32_t seed, std::vector<bool> * flipped)
{
  if (!(fraction >= 0.0 && fraction <= 1.0))
  {
    std::ostringstream os;
    os << "FlipRandomFaces: fraction must be in [0, 1] (got " << fraction << ")";
    throw std::invalid_argument(os.str());
  }
  const std::size_t        nFaces = mesh.faces.size();
  const auto               count = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(nFaces)));
  std::vector<std::size_t> order(nFaces);
  std::iota(order.begin(), order.end(), 0);
  RandomSource random(seed);
  for (std::size_t k = 0; k < count; ++k) // partial Fisher-Yates
  {
    std::swap(order[k], order[k + random.Index(nFaces - k)]);
  }
  if (flipped != nullptr)
  {
    flipped->assign(nFaces, false);
  }
  for (std::size_t k = 0; k < count; ++k)
  {
    std::swap(mesh.faces[order[k]][1], mesh.faces[order[k]][2]);
    if (flipped != nullptr)
    {
      (*flipped)[order[k]] = true;
    }
  }
  return count;
}

double
MeanEdgeLength(const TriangleMesh & mesh)
{
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.faces.size());
  for (const auto & f : mesh.faces)
  {
    for (unsigned k = 0; k < 3; ++k)
    {
      const std::uint64_t a = std::min(f[k], f[(k + 1) % 3]);
      const std::uint64_t b = std::max(f[k], f[(k + 1) % 3]);
      edges.push_back((a << 32) | b);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty())
  {
    return 0.0;
  }
  double sum = 0.0;
  for (std::uint64_t e : edges)
  {
    sum += mesh.vertices.at(e >> 32).EuclideanDistanceTo(mesh.vertices.at(e & 0xffffffffu));
  }
  return sum / static_cast<double>(edges.size());
}

} // namespace testing
} // namespace tubevote
