/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  Validation on real data: compares a centerline graph (ours) with a
 *  reference centerline read from a VTK polydata (VMTK centerlines, with a
 *  radius array) or an SWC tree. Header-only, used by the validation tests
 *  and by the tvCompareCenterline tool (Utilities/validate.sh).
 *
 *  How the comparison is done (Documentation/Validation.md repeats it):
 *  - The reference is a set of segments between points that carry a radius.
 *    It is resampled every `Step` mm. Polylines that share a trunk (VMTK
 *    writes one polyline per inlet-outlet path) are deduplicated: a sample
 *    of a polyline closer than DedupFactor x r to a kept sample of another
 *    polyline is dropped.
 *  - Recall: fraction of the kept reference samples (with r >= MinimumRadius)
 *    within Tolerance x r_ref of a graph edge (segment distance).
 *  - Precision: graph samples (every vertex and points every Step mm along
 *    edges); a sample matches when its distance to the reference segments is
 *    <= PrecisionTolerance x r at the nearest reference point. A sample whose
 *    nearest reference point is a free end of the reference (a degree-1
 *    reference point) and which lies within EndAllowance x r_end of it is
 *    "beyond the end" (the reference stops short of open ends, by about one
 *    radius, while we go on to the rim): it is left out of precision and
 *    counted separately, so extra length at open ends is not penalised.
 *  - Radius error: over the matched graph vertices whose reference radius is
 *    >= MinimumRadius, mean (and median, signed mean) of
 *    |r_ours - r_ref| / r_ref, r_ref at the nearest reference point.
 *  Everything is brute force (O(samples x segments)): fine for < 1e5 x 1e4.
 *=========================================================================*/
#ifndef tvValidationCompare_h
#define tvValidationCompare_h

#include "itkCenterlineGraph.h"
#include "tvCenterlineGraphIO.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tubevote
{
namespace validation
{
using P3 = std::array<double, 3>;

/** Reference centerline: points with a radius, segments, and the polyline
 * each segment belongs to (for the deduplication of shared trunks). */
struct Reference
{
  std::vector<P3>                                  Points;
  std::vector<double>                              Radius;
  std::vector<std::pair<std::size_t, std::size_t>> Segments;
  std::vector<std::size_t>                         SegmentLine; ///< polyline id of each segment
  std::size_t                                      NumberOfLines{ 0 };
};

inline double
Dot(const P3 & a, const P3 & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline P3
Sub(const P3 & a, const P3 & b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
inline double
Dist(const P3 & a, const P3 & b)
{
  const P3 d = Sub(a, b);
  return std::sqrt(Dot(d, d));
}

/** Distance from p to segment [a, b]; t in [0, 1] receives the parameter. */
inline double
SegmentDistance(const P3 & p, const P3 & a, const P3 & b, double & t)
{
  const P3     ab = Sub(b, a);
  const double l2 = Dot(ab, ab);
  t = l2 > 0.0 ? std::clamp(Dot(Sub(p, a), ab) / l2, 0.0, 1.0) : 0.0;
  const P3 q{ a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2] };
  return Dist(p, q);
}

/** Reads a VTK polydata (.vtp XML or legacy .vtk) with polyline cells and a
 * point radius array (the first of MaximumInscribedSphereRadius, Radius,
 * radius that exists). Throws std::runtime_error. */
inline Reference
ReadReferencePolyData(const std::string & path)
{
  vtkSmartPointer<vtkPolyData> poly;
  if (path.size() > 4 && path.substr(path.size() - 4) == ".vtp")
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    poly = reader->GetOutput();
  }
  else
  {
    vtkNew<vtkPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    poly = reader->GetOutput();
  }
  if (!poly || poly->GetNumberOfPoints() == 0)
  {
    throw std::runtime_error("cannot read a polydata with points from " + path);
  }
  vtkDataArray * radius = nullptr;
  for (const char * name : { "MaximumInscribedSphereRadius", "Radius", "radius" })
  {
    if (!radius)
      radius = poly->GetPointData()->GetArray(name);
  }
  if (!radius)
  {
    throw std::runtime_error(path + ": no radius array (MaximumInscribedSphereRadius, Radius or radius)");
  }
  Reference ref;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i)
  {
    double x[3];
    poly->GetPoint(i, x);
    ref.Points.push_back({ x[0], x[1], x[2] });
    ref.Radius.push_back(radius->GetTuple1(i));
  }
  vtkCellArray * lines = poly->GetLines();
  lines->InitTraversal();
  vtkNew<vtkIdList> ids;
  while (lines->GetNextCell(ids))
  {
    for (vtkIdType k = 1; k < ids->GetNumberOfIds(); ++k)
    {
      const auto a = static_cast<std::size_t>(ids->GetId(k - 1));
      const auto b = static_cast<std::size_t>(ids->GetId(k));
      if (a != b)
      {
        ref.Segments.emplace_back(a, b);
        ref.SegmentLine.push_back(ref.NumberOfLines);
      }
    }
    ++ref.NumberOfLines;
  }
  if (ref.Segments.empty())
  {
    throw std::runtime_error(path + ": no line segments");
  }
  return ref;
}

/** Reads an SWC tree (one "line": a tree has no duplicated trunk). */
inline Reference
ReadReferenceSWC(const std::string & path)
{
  const auto                        rows = ReadSWC(path);
  Reference                         ref;
  std::map<long long, std::size_t>  index;
  for (const auto & r : rows)
  {
    index[r.id] = ref.Points.size();
    ref.Points.push_back({ r.position[0], r.position[1], r.position[2] });
    ref.Radius.push_back(r.radius);
  }
  for (const auto & r : rows)
  {
    if (r.parent >= 0)
    {
      ref.Segments.emplace_back(index.at(r.parent), index.at(r.id));
      ref.SegmentLine.push_back(0);
    }
  }
  ref.NumberOfLines = 1;
  return ref;
}

/** Reads .swc with ReadReferenceSWC, anything else with ReadReferencePolyData. */
inline Reference
ReadReference(const std::string & path)
{
  if (path.size() > 4 && path.substr(path.size() - 4) == ".swc")
    return ReadReferenceSWC(path);
  return ReadReferencePolyData(path);
}

/** Multiplies coordinates by `scale` per axis and radii by `radiusScale`
 * (e.g. (-1,-1,1) to map RAS to LPS). */
inline void
TransformReference(Reference & ref, const P3 & scale, double radiusScale = 1.0)
{
  for (auto & p : ref.Points)
    for (int k = 0; k < 3; ++k)
      p[k] *= scale[k];
  for (auto & r : ref.Radius)
    r *= radiusScale;
}

struct CompareOptions
{
  double Tolerance{ 0.5 };          ///< recall: distance <= Tolerance x r_ref
  double PrecisionTolerance{ 0.5 }; ///< precision: distance <= this x r_ref
  double MinimumRadius{ 0.0 };      ///< recall and radius error only over r_ref >= this
  double MaximumRadius{ std::numeric_limits<double>::infinity() }; ///< ... and r_ref < this
  double EndAllowance{ 2.0 };       ///< beyond-the-end zone, in end radii
  double Step{ 0.0 };               ///< sampling step (mm); 0: 0.2 x median reference radius
  double DedupFactor{ 0.5 };        ///< shared-trunk deduplication distance, in radii
};

struct Comparison
{
  double      Precision{ 0.0 };
  double      Recall{ 0.0 };
  double      RadiusError{ std::numeric_limits<double>::quiet_NaN() };       ///< mean relative
  double      MedianRadiusError{ std::numeric_limits<double>::quiet_NaN() };
  double      RadiusBias{ std::numeric_limits<double>::quiet_NaN() };        ///< signed mean relative
  double      MeanDistance{ std::numeric_limits<double>::quiet_NaN() };      ///< graph samples to reference (mm)
  std::size_t NumberOfReferenceSamples{ 0 };  ///< kept, r >= MinimumRadius
  std::size_t NumberOfDuplicateSamples{ 0 };  ///< dropped as shared trunk
  std::size_t NumberOfGraphSamples{ 0 };      ///< counted in precision
  std::size_t NumberOfBeyondEndSamples{ 0 };  ///< left out of precision
  std::size_t NumberOfRadiusVertices{ 0 };
  double      ReferenceLength{ 0.0 };         ///< after deduplication (mm)
  double      GraphLength{ 0.0 };
  std::size_t Vertices{ 0 }, Edges{ 0 }, Components{ 0 }, Junctions{ 0 }, Endpoints{ 0 }, Cycles{ 0 };
  double      Step{ 0.0 };
};

inline std::ostream &
operator<<(std::ostream & os, const Comparison & c)
{
  os << "precision " << c.Precision << " recall " << c.Recall << " radius_error " << c.RadiusError
     << " radius_median_error " << c.MedianRadiusError << " radius_bias " << c.RadiusBias << " mean_distance "
     << c.MeanDistance << " components " << c.Components << " junctions " << c.Junctions << " endpoints "
     << c.Endpoints << " cycles " << c.Cycles << " vertices " << c.Vertices << " graph_length " << c.GraphLength
     << " reference_length " << c.ReferenceLength << " reference_samples " << c.NumberOfReferenceSamples
     << " duplicates " << c.NumberOfDuplicateSamples << " graph_samples " << c.NumberOfGraphSamples
     << " beyond_end " << c.NumberOfBeyondEndSamples;
  return os;
}

inline Comparison
Compare(const itk::CenterlineGraph & graph, const Reference & ref, const CompareOptions & o = CompareOptions())
{
  Comparison c;
  c.Vertices = graph.GetNumberOfVertices();
  c.Edges = graph.GetNumberOfEdges();
  c.Components = graph.GetNumberOfComponents();
  c.Junctions = graph.GetJunctions().size();
  c.Endpoints = graph.GetEndpoints().size();
  c.Cycles = graph.GetNumberOfCycles();
  c.GraphLength = graph.GetTotalLength();

  std::vector<double> sorted = ref.Radius;
  std::sort(sorted.begin(), sorted.end());
  c.Step = o.Step > 0.0 ? o.Step : 0.2 * sorted[sorted.size() / 2];

  // Graph geometry.
  std::vector<P3>     gp;
  std::vector<double> gr;
  for (const auto & v : graph.GetVertices())
  {
    gp.push_back({ v.Position[0], v.Position[1], v.Position[2] });
    gr.push_back(v.Radius);
  }
  const auto & gEdges = graph.GetEdges();
  auto         distanceToGraph = [&](const P3 & p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto & e : gEdges)
    {
      double t;
      best = std::min(best, SegmentDistance(p, gp[e.first], gp[e.second], t));
    }
    if (gEdges.empty())
      for (const auto & q : gp)
        best = std::min(best, Dist(p, q));
    return best;
  };

  // Reference degrees (free ends).
  std::vector<int> degree(ref.Points.size(), 0);
  for (const auto & s : ref.Segments)
  {
    ++degree[s.first];
    ++degree[s.second];
  }
  struct Nearest
  {
    double Distance;
    double Radius;
    bool   AtFreeEnd;
    double EndRadius;
  };
  auto nearestReference = [&](const P3 & p) {
    Nearest     n{ std::numeric_limits<double>::infinity(), 0.0, false, 0.0 };
    for (const auto & s : ref.Segments)
    {
      double       t;
      const double d = SegmentDistance(p, ref.Points[s.first], ref.Points[s.second], t);
      if (d < n.Distance)
      {
        n.Distance = d;
        n.Radius = (1.0 - t) * ref.Radius[s.first] + t * ref.Radius[s.second];
        n.AtFreeEnd = (t <= 0.0 && degree[s.first] == 1) || (t >= 1.0 && degree[s.second] == 1);
        n.EndRadius = t <= 0.5 ? ref.Radius[s.first] : ref.Radius[s.second];
      }
    }
    return n;
  };

  // Reference samples, deduplicated across polylines (hash grid of kept samples).
  struct Sample
  {
    P3          P;
    double      R;
    std::size_t Line;
  };
  std::vector<Sample> kept;
  const double        cell = std::max(c.Step, o.DedupFactor * sorted.back());
  std::map<std::array<long, 3>, std::vector<std::size_t>> hash;
  auto key = [&](const P3 & p) {
    return std::array<long, 3>{ static_cast<long>(std::floor(p[0] / cell)), static_cast<long>(std::floor(p[1] / cell)),
                                static_cast<long>(std::floor(p[2] / cell)) };
  };
  auto isDuplicate = [&](const Sample & s) {
    if (ref.NumberOfLines < 2)
      return false;
    const auto k = key(s.P);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz)
        {
          const auto it = hash.find({ k[0] + dx, k[1] + dy, k[2] + dz });
          if (it == hash.end())
            continue;
          for (const auto id : it->second)
            if (kept[id].Line != s.Line && Dist(kept[id].P, s.P) <= o.DedupFactor * s.R)
              return true;
        }
    return false;
  };
  for (std::size_t si = 0; si < ref.Segments.size(); ++si)
  {
    const auto & s = ref.Segments[si];
    const P3 &   a = ref.Points[s.first];
    const P3 &   b = ref.Points[s.second];
    const double len = Dist(a, b);
    const int    n = std::max(1, static_cast<int>(std::ceil(len / c.Step)));
    // Samples at t = 0 .. (n-1)/n; the end of a polyline is added by its last segment.
    const bool last = degree[s.second] == 1 || si + 1 == ref.Segments.size() || ref.Segments[si + 1].first != s.second;
    bool       anyKept = false;
    for (int k = 0; k <= (last ? n : n - 1); ++k)
    {
      const double t = static_cast<double>(k) / n;
      Sample       sample{ { a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]) },
                     (1.0 - t) * ref.Radius[s.first] + t * ref.Radius[s.second], ref.SegmentLine[si] };
      if (isDuplicate(sample))
      {
        ++c.NumberOfDuplicateSamples;
        continue;
      }
      anyKept = true;
      hash[key(sample.P)].push_back(kept.size());
      kept.push_back(sample);
    }
    if (anyKept)
      c.ReferenceLength += len;
  }

  // Recall.
  std::size_t matched = 0;
  for (const auto & s : kept)
  {
    if (s.R < o.MinimumRadius || !(s.R < o.MaximumRadius))
      continue;
    ++c.NumberOfReferenceSamples;
    if (distanceToGraph(s.P) <= o.Tolerance * s.R)
      ++matched;
  }
  c.Recall = c.NumberOfReferenceSamples ? static_cast<double>(matched) / c.NumberOfReferenceSamples : 0.0;

  // Precision: vertices, then interior edge samples.
  std::vector<P3> samples = gp;
  for (const auto & e : gEdges)
  {
    const P3 &   a = gp[e.first];
    const P3 &   b = gp[e.second];
    const int    n = static_cast<int>(std::ceil(Dist(a, b) / c.Step));
    for (int k = 1; k < n; ++k)
    {
      const double t = static_cast<double>(k) / n;
      samples.push_back({ a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]) });
    }
  }
  std::size_t         good = 0;
  double              sumDistance = 0.0;
  std::vector<double> radiusErrors;
  double              bias = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    const Nearest n = nearestReference(samples[i]);
    if (n.AtFreeEnd && n.Distance <= o.EndAllowance * n.EndRadius)
    {
      ++c.NumberOfBeyondEndSamples;
      continue;
    }
    ++c.NumberOfGraphSamples;
    sumDistance += n.Distance;
    const bool ok = n.Distance <= o.PrecisionTolerance * n.Radius;
    if (ok)
      ++good;
    if (ok && i < gp.size() && n.Radius >= o.MinimumRadius && n.Radius < o.MaximumRadius && n.Radius > 0.0)
    {
      const double rel = (gr[i] - n.Radius) / n.Radius;
      radiusErrors.push_back(std::abs(rel));
      bias += rel;
    }
  }
  c.Precision = c.NumberOfGraphSamples ? static_cast<double>(good) / c.NumberOfGraphSamples : 0.0;
  if (c.NumberOfGraphSamples)
    c.MeanDistance = sumDistance / c.NumberOfGraphSamples;
  c.NumberOfRadiusVertices = radiusErrors.size();
  if (!radiusErrors.empty())
  {
    c.RadiusError = std::accumulate(radiusErrors.begin(), radiusErrors.end(), 0.0) / radiusErrors.size();
    c.RadiusBias = bias / radiusErrors.size();
    std::nth_element(radiusErrors.begin(), radiusErrors.begin() + radiusErrors.size() / 2, radiusErrors.end());
    c.MedianRadiusError = radiusErrors[radiusErrors.size() / 2];
  }
  return c;
}

} // namespace validation
} // namespace tubevote

#endif
