/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDisjointSets_h
#define itkDisjointSets_h

#include <algorithm>
#include <numeric>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** \class DisjointSets
 * \brief Union-find over the ids 0..n-1 whose root is always the smallest id
 * of its set, so that the sets and their representatives depend only on the
 * unions made, not on their order.
 *
 * Hand-written: ITK's connected components work on images, and its
 * EquivalencyTable (label equivalences in a hash map) must be flattened
 * before lookups, while the graph filters interleave unions and finds over
 * dense ids, where a vector with path halving keeps Find() near constant;
 * Boost's disjoint_sets would be the only Boost dependency.
 * \ingroup TubeVoteCore */
template <typename TId>
class DisjointSets
{
public:
  explicit DisjointSets(std::size_t n)
    : m_Parent(n)
  {
    std::iota(m_Parent.begin(), m_Parent.end(), TId{ 0 });
  }

  TId
  Find(TId v)
  {
    while (m_Parent[v] != v)
    {
      m_Parent[v] = m_Parent[m_Parent[v]];
      v = m_Parent[v];
    }
    return v;
  }

  /** Joins the sets of a and b; the smaller root becomes the root. */
  void
  Union(TId a, TId b)
  {
    a = this->Find(a);
    b = this->Find(b);
    if (a != b)
    {
      m_Parent[std::max(a, b)] = std::min(a, b);
    }
  }

private:
  std::vector<TId> m_Parent;
};
} // namespace TubeVoteDetail
} // namespace itk

#endif
