/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkForegroundVoxelSearch_h
#define itkForegroundVoxelSearch_h

#include "itkCenterlineGraph.h"
#include "itkLazyZeroImageContainer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** \brief Dijkstra over the foreground voxels of a mask, in a box.
 *
 * Shared by the filters that follow a segmentation's foreground from the
 * graph (CenterlineGraphForegroundBridgingFilter,
 * CenterlineGraphEndpointExtensionFilter). 26-connected; a step costs its
 * physical length (the mask's spacing; its direction is orthonormal, so it
 * does not change lengths). The box is a sub-region of the mask's buffered
 * region; 5 bytes per box voxel (distance and predecessor) up to 256 Mi
 * voxels, zero-filled and resident only where the search reaches, and a
 * hash map of the reached voxels beyond.
 *
 * Hand-written rather than ITK's FastMarchingImageFilter: the callers need
 * the predecessor of each voxel (to trace the path back), the search must
 * stop at the first voxel that satisfies a test, and the box is small and
 * local, so a whole-image speed image would cost more than the search.
 */
template <typename TMaskImage>
class ForegroundVoxelSearch
{
public:
  using IndexType = std::array<IndexValueType, 3>;
  using PointType = CenterlineGraph::PointType;

  explicit ForegroundVoxelSearch(const TMaskImage * mask)
    : m_Mask(mask)
    , m_Start(mask->GetBufferedRegion().GetIndex())
    , m_Size(mask->GetBufferedRegion().GetSize())
  {
    const auto   spacing = mask->GetSpacing();
    unsigned int k = 0;
    for (int z = -1; z <= 1; ++z)
    {
      for (int y = -1; y <= 1; ++y)
      {
        for (int x = -1; x <= 1; ++x)
        {
          if (x == 0 && y == 0 && z == 0)
          {
            continue;
          }
          m_Offsets[k] = { x, y, z };
          m_Lengths[k] =
            std::sqrt(std::pow(x * spacing[0], 2) + std::pow(y * spacing[1], 2) + std::pow(z * spacing[2], 2));
          ++k;
        }
      }
    }
  }

  bool
  IsForeground(const IndexType & i) const
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (i[k] < m_Start[k] || i[k] >= m_Start[k] + static_cast<IndexValueType>(m_Size[k]))
      {
        return false;
      }
    }
    const auto offset = static_cast<std::size_t>(i[0] - m_Start[0]) +
                        m_Size[0] * (static_cast<std::size_t>(i[1] - m_Start[1]) +
                                     m_Size[1] * static_cast<std::size_t>(i[2] - m_Start[2]));
    return m_Mask->GetBufferPointer()[offset] != typename TMaskImage::PixelType{};
  }

  /** True on the faces of the mask's buffered region. */
  bool
  IsOnRegionBorder(const IndexType & i) const
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (i[k] == m_Start[k] || i[k] == m_Start[k] + static_cast<IndexValueType>(m_Size[k]) - 1)
      {
        return true;
      }
    }
    return false;
  }

  PointType
  Centre(const IndexType & i) const
  {
    typename TMaskImage::IndexType index;
    std::copy(i.begin(), i.end(), index.m_InternalArray);
    PointType p;
    m_Mask->TransformIndexToPhysicalPoint(index, p);
    return p;
  }

  /** The voxel of p (rounded), or, when that is background, the foreground
   * voxel among its 26 neighbours nearest to p; false when there is none. */
  bool
  FindSeedVoxel(const PointType & p, IndexType & seed, double & distance) const
  {
    const auto continuous = m_Mask->template TransformPhysicalPointToContinuousIndex<double>(p);
    IndexType  centre;
    for (unsigned int k = 0; k < 3; ++k)
    {
      centre[k] = static_cast<IndexValueType>(std::floor(continuous[k] + 0.5));
    }
    if (this->IsForeground(centre))
    {
      seed = centre;
      distance = this->Centre(centre).EuclideanDistanceTo(p);
      return true;
    }
    distance = std::numeric_limits<double>::infinity();
    for (const auto & o : m_Offsets)
    {
      const IndexType n{ centre[0] + o[0], centre[1] + o[1], centre[2] + o[2] };
      if (this->IsForeground(n))
      {
        const double d = this->Centre(n).EuclideanDistanceTo(p);
        if (d < distance)
        {
          distance = d;
          seed = n;
        }
      }
    }
    return std::isfinite(distance);
  }

  /** The box of the given voxels grown by `margin` mm, clipped to the mask. */
  void
  SetBox(const std::vector<IndexType> & voxels, double margin)
  {
    const auto spacing = m_Mask->GetSpacing();
    for (unsigned int k = 0; k < 3; ++k)
    {
      m_Lo[k] = std::numeric_limits<IndexValueType>::max();
      m_Hi[k] = std::numeric_limits<IndexValueType>::lowest();
    }
    for (const IndexType & v : voxels)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        m_Lo[k] = std::min(m_Lo[k], v[k]);
        m_Hi[k] = std::max(m_Hi[k], v[k]);
      }
    }
    for (unsigned int k = 0; k < 3; ++k)
    {
      const auto pad = static_cast<IndexValueType>(std::ceil(margin / spacing[k]));
      m_Lo[k] = std::max(m_Lo[k] - pad, m_Start[k]);
      m_Hi[k] = std::min(m_Hi[k] + pad, m_Start[k] + static_cast<IndexValueType>(m_Size[k]) - 1);
      m_Dims[k] = static_cast<std::size_t>(std::max<IndexValueType>(0, m_Hi[k] - m_Lo[k] + 1));
    }
    const std::size_t n = m_Dims[0] * m_Dims[1] * m_Dims[2];
    m_Distance.Release();
    m_Predecessor.Release();
    m_Sparse = n > DenseLimit;
    if (!m_Sparse)
    {
      // Lazily mapped zero pages (ZeroBuffer), so that only the pages of
      // the voxels the search reaches become resident (a thick knot's box
      // at 0.25 mm holds 60 M voxels, of which it reaches a tenth). Zero
      // stands for "not reached" (Encode).
      m_Distance.Allocate(n * sizeof(std::uint32_t));
      m_Predecessor.Allocate(n);
      m_Sparse = !m_Distance.Data() || !m_Predecessor.Data();
    }
    m_SparseState.clear();
    m_Queue = Queue();
  }

  /** Adds a start voxel (inside the box) at the given distance. */
  void
  AddSeed(const IndexType & i, double distance)
  {
    const std::size_t l = this->Linear(i);
    if (distance < static_cast<double>(this->DistanceAt(l)))
    {
      this->Set(l, static_cast<float>(distance), Seeded);
      m_Queue.emplace(static_cast<double>(this->DistanceAt(l)), l);
    }
  }

  /** What the search does after visiting a voxel. */
  enum class Visit
  {
    Expand, ///< go on through its neighbours
    Skip,   ///< do not pass through it
    Stop    ///< end the search here
  };

  /** Runs the search in order of distance up to `limit` mm. `visit(voxel,
   * distance)` is called once per voxel reached; when it returns Stop, the
   * search returns true with that voxel in `stop`. */
  bool
  Run(double limit, const std::function<Visit(const IndexType &, double)> & visit, IndexType & stop)
  {
    while (!m_Queue.empty())
    {
      const auto [d, l] = m_Queue.top();
      m_Queue.pop();
      if (d > static_cast<double>(this->DistanceAt(l)))
      {
        continue; // stale entry
      }
      if (d > limit)
      {
        return false;
      }
      const IndexType index = this->Unlinear(l);
      const Visit next = visit(index, d);
      if (next == Visit::Stop)
      {
        stop = index;
        return true;
      }
      if (next == Visit::Skip)
      {
        continue;
      }
      for (unsigned int k = 0; k < 26; ++k)
      {
        const auto &    o = m_Offsets[k];
        const IndexType n{ index[0] + o[0], index[1] + o[1], index[2] + o[2] };
        if (!this->InBox(n) || !this->IsForeground(n))
        {
          continue;
        }
        const std::size_t nl = this->Linear(n);
        const double      nd = d + m_Lengths[k];
        if (nd < static_cast<double>(this->DistanceAt(nl)))
        {
          this->Set(nl, static_cast<float>(nd), static_cast<std::uint8_t>(k));
          m_Queue.emplace(static_cast<double>(this->DistanceAt(nl)), nl);
        }
      }
    }
    return false;
  }

  /** The voxels from the seed that reached `end` to `end`, both included. */
  std::vector<IndexType>
  TracePath(IndexType end) const
  {
    std::vector<IndexType> path{ end };
    for (std::size_t l = this->Linear(end); this->PredecessorAt(l) != Seeded; l = this->Linear(end))
    {
      const auto & o = m_Offsets[this->PredecessorAt(l)];
      end = { end[0] - o[0], end[1] - o[1], end[2] - o[2] };
      path.push_back(end);
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  bool
  InBox(const IndexType & i) const
  {
    return i[0] >= m_Lo[0] && i[0] <= m_Hi[0] && i[1] >= m_Lo[1] && i[1] <= m_Hi[1] && i[2] >= m_Lo[2] &&
           i[2] <= m_Hi[2];
  }

private:
  static constexpr std::uint8_t Seeded = 26;
  /** Boxes of more voxels keep the reached voxels in a hash map instead of
   * dense arrays (256 Mi voxels: 1.25 GB of address space, of which only the
   * reached voxels' pages are resident), as when the zero-filled arrays
   * cannot be had. */
  static constexpr std::size_t DenseLimit = std::size_t{ 1 } << 28;

  /** The dense arrays hold the distance's bits XOR those of +infinity, and
   * the predecessor XOR Seeded: zero, as calloc leaves them, reads as not
   * reached. Exact both ways. */
  static constexpr std::uint32_t InfinityBits = 0x7f800000u; // IEEE 754 single +infinity
  static std::uint32_t
  Encode(float distance)
  {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &distance, sizeof(bits));
    return bits ^ InfinityBits;
  }
  static float
  Decode(std::uint32_t stored)
  {
    stored ^= InfinityBits;
    float distance = 0.0f;
    std::memcpy(&distance, &stored, sizeof(distance));
    return distance;
  }

  float
  DistanceAt(std::size_t l) const
  {
    if (!m_Sparse)
    {
      return Decode(static_cast<const std::uint32_t *>(m_Distance.Data())[l]);
    }
    const auto it = m_SparseState.find(l);
    return it == m_SparseState.end() ? std::numeric_limits<float>::infinity() : it->second.first;
  }
  std::uint8_t
  PredecessorAt(std::size_t l) const
  {
    if (!m_Sparse)
    {
      return static_cast<std::uint8_t>(static_cast<const std::uint8_t *>(m_Predecessor.Data())[l] ^ Seeded);
    }
    const auto it = m_SparseState.find(l);
    return it == m_SparseState.end() ? Seeded : it->second.second;
  }
  void
  Set(std::size_t l, float distance, std::uint8_t predecessor)
  {
    if (m_Sparse)
    {
      m_SparseState[l] = { distance, predecessor };
      return;
    }
    static_cast<std::uint32_t *>(m_Distance.Data())[l] = Encode(distance);
    static_cast<std::uint8_t *>(m_Predecessor.Data())[l] = static_cast<std::uint8_t>(predecessor ^ Seeded);
  }
  using QueueEntry = std::pair<double, std::size_t>;
  using Queue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<QueueEntry>>;

  std::size_t
  Linear(const IndexType & i) const
  {
    return static_cast<std::size_t>(i[0] - m_Lo[0]) +
           m_Dims[0] * (static_cast<std::size_t>(i[1] - m_Lo[1]) + m_Dims[1] * static_cast<std::size_t>(i[2] - m_Lo[2]));
  }
  IndexType
  Unlinear(std::size_t l) const
  {
    return { m_Lo[0] + static_cast<IndexValueType>(l % m_Dims[0]),
             m_Lo[1] + static_cast<IndexValueType>((l / m_Dims[0]) % m_Dims[1]),
             m_Lo[2] + static_cast<IndexValueType>(l / (m_Dims[0] * m_Dims[1])) };
  }

  const TMaskImage *                   m_Mask;
  typename TMaskImage::IndexType       m_Start;
  typename TMaskImage::SizeType        m_Size;
  std::array<std::array<int, 3>, 26>   m_Offsets{};
  std::array<double, 26>               m_Lengths{};
  IndexType                            m_Lo{};
  IndexType                            m_Hi{};
  std::array<std::size_t, 3>           m_Dims{};
  /** Zero-filled bytes: from 1 MiB on, lazily mapped zero pages of 4 KiB
   * (MapLazyZero without huge pages), released with munmap rather than into
   * LazyZeroCache, which would keep them resident; below, or where no
   * mapping can be had, calloc. Null when neither can. */
  class ZeroBuffer
  {
  public:
    ZeroBuffer() = default;
    ZeroBuffer(const ZeroBuffer &) = delete;
    ZeroBuffer &
    operator=(const ZeroBuffer &) = delete;
    ~ZeroBuffer() { this->Release(); }

    void
    Allocate(std::size_t bytes)
    {
      this->Release();
      if (bytes >= (std::size_t{ 1 } << 20))
      {
        m_Data = MapLazyZero(bytes, m_Mapped, false);
      }
      if (m_Data == nullptr)
      {
        m_Mapped = 0;
        m_Data = std::calloc(std::max<std::size_t>(bytes, 1), 1);
      }
    }
    void
    Release()
    {
#if ITK_TUBEVOTE_LAZY_ZERO
      if (m_Mapped > 0)
        munmap(m_Data, m_Mapped);
      else
#endif
        std::free(m_Data);
      m_Data = nullptr;
      m_Mapped = 0;
    }
    void *
    Data() const
    {
      return m_Data;
    }

  private:
    void *      m_Data{ nullptr };
    std::size_t m_Mapped{ 0 };
  };
  ZeroBuffer m_Distance;    // uint32 per box voxel, Encode()d
  ZeroBuffer m_Predecessor; // uint8 per box voxel, XOR Seeded
  bool                                 m_Sparse{ false };
  std::unordered_map<std::size_t, std::pair<float, std::uint8_t>> m_SparseState;
  Queue                                m_Queue;
};
} // namespace TubeVoteDetail
} // namespace itk

#endif
