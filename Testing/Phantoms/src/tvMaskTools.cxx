/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMaskTools.h"
#include "tvRandom.h"

#include "itkBinaryMask3DMeshSource.h"
#include "itkBinaryThresholdImageFilter.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace tubevote
{
namespace testing
{
namespace
{
/** Flat 0/1 copy of a mask with its size and strides, for face-neighbour
 * tests by offset; voxels on the image border have no outside neighbour. */
struct FlatMask
{
  std::vector<unsigned char> Values;
  std::array<std::size_t, 3> Size{ { 0, 0, 0 } };
  std::array<std::ptrdiff_t, 3> Stride{ { 1, 0, 0 } };

  explicit FlatMask(const MaskImageType * mask)
  {
    const auto region = mask->GetBufferedRegion();
    for (unsigned d = 0; d < 3; ++d)
    {
      Size[d] = region.GetSize()[d];
    }
    Stride[1] = static_cast<std::ptrdiff_t>(Size[0]);
    Stride[2] = static_cast<std::ptrdiff_t>(Size[0] * Size[1]);
    Values.reserve(region.GetNumberOfPixels());
    for (itk::ImageRegionConstIterator<MaskImageType> it(mask, region); !it.IsAtEnd(); ++it)
    {
      Values.push_back(it.Get() != 0 ? 1 : 0);
    }
  }

  /** Face-connected components of the non-zero entries of `values` (same
   * layout): label >= 0 per foreground voxel, -1 elsewhere. */
  std::vector<int>
  Label(const std::vector<unsigned char> & values) const
  {
    std::vector<int>         label(values.size(), -1);
    std::vector<std::size_t> stack;
    int                      next = 0;
    for (std::size_t seed = 0; seed < values.size(); ++seed)
    {
      if (!values[seed] || label[seed] >= 0)
        continue;
      label[seed] = next;
      stack.push_back(seed);
      while (!stack.empty())
      {
        const std::size_t i = stack.back();
        stack.pop_back();
        this->ForEachFaceNeighbour(i, [&](std::size_t j) {
          if (values[j] && label[j] < 0)
          {
            label[j] = next;
            stack.push_back(j);
          }
        });
      }
      ++next;
    }
    return label;
  }

  static std::size_t
  NumberOfLabels(const std::vector<int> & label)
  {
    int most = -1;
    for (int l : label)
      most = std::max(most, l);
    return static_cast<std::size_t>(most + 1);
  }

  /** Calls f(neighbour offset) for the face neighbours inside the image. */
  template <typename F>
  void
  ForEachFaceNeighbour(std::size_t i, F && f) const
  {
    const std::size_t c[3] = { i % Size[0], (i / Size[0]) % Size[1], i / (Size[0] * Size[1]) };
    for (unsigned d = 0; d < 3; ++d)
    {
      if (c[d] > 0)
        f(i - static_cast<std::size_t>(Stride[d]));
      if (c[d] + 1 < Size[d])
        f(i + static_cast<std::size_t>(Stride[d]));
    }
  }
};
} // namespace

MaskImageType::Pointer
AddBoundaryNoise(const MaskImageType * mask, double probability, std::uint32_t seed, BoundaryNoiseStatistics * statistics)
{
  if (mask == nullptr)
  {
    throw std::invalid_argument("AddBoundaryNoise: null mask");
  }
  if (!(probability >= 0.0 && probability <= 1.0))
  {
    std::ostringstream os;
    os << "AddBoundaryNoise: probability must be in [0, 1] (got " << probability << ")";
    throw std::invalid_argument(os.str());
  }
  const FlatMask    in(mask);
  const std::size_t n = in.Values.size();
  // 0 background, 1 interior, 2 inner layer, 3 outer layer.
  std::vector<unsigned char> layer(n, 0);
  BoundaryNoiseStatistics    stats;
  for (std::size_t i = 0; i < n; ++i)
  {
    bool differs = false;
    in.ForEachFaceNeighbour(i, [&](std::size_t j) { differs = differs || in.Values[j] != in.Values[i]; });
    layer[i] = in.Values[i] ? (differs ? 2 : 1) : (differs ? 3 : 0);
    stats.InnerLayer += layer[i] == 2 ? 1 : 0;
    stats.OuterLayer += layer[i] == 3 ? 1 : 0;
  }
  // One draw per boundary voxel in index order; a draw below the probability
  // sets bit 4 of the layer code.
  RandomSource   random(seed);
  constexpr auto Drawn = static_cast<unsigned char>(16);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (layer[i] >= 2 && random.Uniform() < probability)
    {
      layer[i] |= Drawn;
    }
  }
  const auto layerOf = [&layer](std::size_t i) { return layer[i] & 15; };
  const auto drawn = [&layer](std::size_t i) { return (layer[i] & 16) != 0; };
  const std::vector<int> label = in.Label(in.Values);
  std::vector<unsigned char> out = in.Values;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (layerOf(i) != 2)
      continue;
    bool interiorNeighbour = false;
    in.ForEachFaceNeighbour(i, [&](std::size_t j) { interiorNeighbour = interiorNeighbour || layerOf(j) == 1; });
    if (interiorNeighbour)
    {
      ++stats.Removable;
      if (drawn(i))
      {
        out[i] = 0;
      }
    }
  }
  // The component an outer voxel would join: the label of its foreground
  // face neighbours when they all share one, else -1.
  auto owner = [&](std::size_t i) {
    int o = -2;
    in.ForEachFaceNeighbour(i, [&](std::size_t j) {
      if (in.Values[j])
        o = (o == -2 || o == label[j]) ? label[j] : -1;
    });
    return o < 0 ? -1 : o;
  };
  std::vector<unsigned char> added(n, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (layerOf(i) != 3)
      continue;
    const int o = owner(i);
    bool      ok = o >= 0;
    // Attached to a voxel that stays, and no outer neighbour of another
    // component (two added voxels would join the components).
    bool attached = false;
    in.ForEachFaceNeighbour(i, [&](std::size_t j) {
      attached = attached || (in.Values[j] && out[j]);
      if (layerOf(j) == 3)
      {
        const int oj = owner(j);
        ok = ok && (oj < 0 || oj == o);
      }
    });
    if (ok && attached)
    {
      ++stats.Addable;
      if (drawn(i))
      {
        added[i] = 1;
      }
    }
  }
  // Restore removed voxels next to the pieces a component broke into, until
  // every component of the input is one piece again.
  for (;;)
  {
    std::vector<unsigned char> now(n);
    for (std::size_t i = 0; i < n; ++i)
      now[i] = out[i] || added[i];
    const std::vector<int> piece = in.Label(now);
    // Size of every piece, and the largest piece of every input component.
    std::vector<std::size_t> size;
    std::vector<int>         pieceOwner;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (piece[i] < 0)
        continue;
      if (static_cast<std::size_t>(piece[i]) >= size.size())
      {
        size.resize(piece[i] + 1, 0);
        pieceOwner.resize(piece[i] + 1, -1);
      }
      ++size[piece[i]];
      if (in.Values[i])
        pieceOwner[piece[i]] = label[i];
    }
    std::vector<int> mainPiece(in.NumberOfLabels(label), -1);
    for (std::size_t k = 0; k < size.size(); ++k)
    {
      const int o = pieceOwner[k];
      if (o >= 0 && (mainPiece[o] < 0 || size[k] > size[mainPiece[o]]))
        mainPiece[o] = static_cast<int>(k);
    }
    std::size_t restored = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (!in.Values[i] || out[i])
        continue;
      bool nextToStray = false;
      in.ForEachFaceNeighbour(i, [&](std::size_t j) {
        nextToStray = nextToStray || (piece[j] >= 0 && piece[j] != mainPiece[label[i]]);
      });
      if (nextToStray)
      {
        out[i] = 1;
        ++restored;
      }
    }
    if (restored == 0)
      break;
  }
  auto result = MaskImageType::New();
  result->CopyInformation(mask);
  result->SetRegions(mask->GetBufferedRegion());
  result->Allocate();
  std::size_t i = 0;
  for (itk::ImageRegionIterator<MaskImageType> it(result, result->GetBufferedRegion()); !it.IsAtEnd(); ++it, ++i)
  {
    const bool value = out[i] || added[i];
    it.Set(value ? 1 : 0);
    stats.Removed += in.Values[i] && !value ? 1 : 0;
    stats.Added += !in.Values[i] && value ? 1 : 0;
  }
  if (statistics != nullptr)
  {
    *statistics = stats;
  }
  return result;
}

std::size_t
CountConnectedComponents(const MaskImageType * mask, bool fullyConnected)
{
  if (mask == nullptr)
  {
    throw std::invalid_argument("CountConnectedComponents: null mask");
  }
  using LabelImageType = itk::Image<unsigned int, 3>;
  auto filter = itk::ConnectedComponentImageFilter<MaskImageType, LabelImageType>::New();
  filter->SetInput(mask);
  filter->SetFullyConnected(fullyConnected);
  filter->Update();
  return filter->GetObjectCount();
}

TriangleMesh
MakeMarchingCubesMesh(const MaskImageType * mask)
{
  if (mask == nullptr)
  {
    throw std::invalid_argument("MakeMarchingCubesMesh: null mask");
  }
  // Binarise to 0 / 1 so that any non-zero label is the object.
  auto binary = itk::BinaryThresholdImageFilter<MaskImageType, MaskImageType>::New();
  binary->SetInput(mask);
  binary->SetLowerThreshold(1);
  binary->SetInsideValue(1);
  binary->SetOutsideValue(0);
  using MeshType = itk::Mesh<double, 3>;
  auto source = itk::BinaryMask3DMeshSource<MaskImageType, MeshType>::New();
  source->SetInput(binary->GetOutput());
  source->SetObjectValue(1);
  source->Update();
  const MeshType * itkMesh = source->GetOutput();
  if (itkMesh->GetNumberOfCells() == 0)
  {
    throw std::invalid_argument("MakeMarchingCubesMesh: the mask has no surface");
  }

  // Merge coincident points (on a lattice of 1e-6 of the smallest spacing),
  // so that faces share vertices, and drop faces that collapse.
  const auto   spacing = mask->GetSpacing();
  const double quantum = 1e-6 * std::min({ spacing[0], spacing[1], spacing[2] });
  TriangleMesh mesh;
  std::map<std::tuple<long long, long long, long long>, std::uint32_t> index;
  std::vector<std::uint32_t>                                           pointId(itkMesh->GetNumberOfPoints());
  for (auto it = itkMesh->GetPoints()->Begin(); it != itkMesh->GetPoints()->End(); ++it)
  {
    const auto & p = it.Value();
    const auto   key = std::make_tuple(std::llround(p[0] / quantum), std::llround(p[1] / quantum),
                                     std::llround(p[2] / quantum));
    auto found = index.find(key);
    if (found == index.end())
    {
      itk::Point<double, 3> q;
      for (unsigned d = 0; d < 3; ++d)
        q[d] = p[d];
      found = index.emplace(key, static_cast<std::uint32_t>(mesh.vertices.size())).first;
      mesh.vertices.push_back(q);
    }
    if (it.Index() >= pointId.size())
      pointId.resize(it.Index() + 1);
    pointId[it.Index()] = found->second;
  }
  for (auto it = itkMesh->GetCells()->Begin(); it != itkMesh->GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    if (cell->GetNumberOfPoints() != 3)
      continue;
    std::array<std::uint32_t, 3> f;
    auto                         ids = cell->PointIdsBegin();
    for (unsigned k = 0; k < 3; ++k)
      f[k] = pointId[ids[k]];
    if (f[0] != f[1] && f[1] != f[2] && f[0] != f[2])
      mesh.faces.push_back(f);
  }
  if (SignedVolume(mesh) < 0.0)
  {
    FlipAllFaces(mesh);
  }
  return mesh;
}

double
SignedVolume(const TriangleMesh & mesh)
{
  double v = 0.0;
  for (const auto & f : mesh.faces)
  {
    const auto & a = mesh.vertices[f[0]];
    const auto & b = mesh.vertices[f[1]];
    const auto & c = mesh.vertices[f[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

std::size_t
CountNonManifoldEdges(const TriangleMesh & mesh, bool * consistent)
{
  // For each undirected edge: number of uses, and the sum of +1 / -1 for its
  // direction (0 when two faces traverse it in opposite directions).
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> edges;
  for (const auto & f : mesh.faces)
  {
    for (unsigned k = 0; k < 3; ++k)
    {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      auto &              e = edges[{ std::min(a, b), std::max(a, b) }];
      ++e.first;
      e.second += a < b ? 1 : -1;
    }
  }
  std::size_t bad = 0;
  bool        ok = true;
  for (const auto & e : edges)
  {
    bad += e.second.first != 2 ? 1 : 0;
    ok = ok && (e.second.first != 2 || e.second.second == 0);
  }
  if (consistent != nullptr)
  {
    *consistent = ok;
  }
  return bad;
}

} // namespace testing
} // namespace tubevote
