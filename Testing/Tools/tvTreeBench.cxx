/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  tvTreeBench: vessel / airway tree phantoms as files, and the score of a
 *  tubevote centerline on them (issue 19).
 *
 *  tvTreeBench make --kind murray|artery-vein|right-angle|knots --out PREFIX
 *                   [--seed S] [--noise P] [--spacing SX SY SZ] [--rotate]
 *                   [--gap G] [--root R] [--branches N] [--terminal T]
 *                   [--taper F] [--mesh]
 *    writes PREFIX.nrrd (uint8 mask, 0 / 1), PREFIX.truth.json (the axis
 *    polylines with radii, tvMakePhantom's format) and, with --mesh,
 *    PREFIX.off (the marching-cubes surface of the mask, wound outward);
 *    prints one "key value" line: the tree and mask figures and the time.
 *
 *  tvTreeBench make --kind log --out PREFIX [--size NX NY NZ]
 *                   [--spacing S S S] [--knots N]
 *    a micro-CT-sized knot mask (issue 20): N knots (default 40) from the
 *    pith at the image's centre line, in an NX x NY x NZ grid (default
 *    2048 x 2048 x 1024), voxelised and gzip-compressed slab by slab into
 *    PREFIX.nrrd, so that the whole mask is never in memory (64 slices at a
 *    time), with PREFIX.truth.json; prints the knots' figures.
 *
 *  tvTreeBench eval --truth PREFIX.truth.json --graph OUT/centerline.json
 *                   [--mask PREFIX.nrrd] [--voxel 0.5] [--verbose]
 *    prints one "key value" line (FormatTreeMetrics in tvGraphMetrics.h);
 *    --verbose adds a table. Tolerance max(0.5 r, 0.5 voxel); junctions match
 *    within max(2 voxels, 2 parent radii), free ends within max(2 voxels, r).
 *=========================================================================*/
#include "tvCenterlineGraphIO.h"
#include "tvGraphMetrics.h"
#include "tvMaskTools.h"
#include "tvMurrayTree.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvTubeTreeIO.h"
#include "tvVoxelize.h"
#include "tvWoodKnots.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkMeshFileWriter.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <zlib.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <stdexcept>

using namespace tubevote::testing;

namespace
{
/** Reads a PREFIX.truth.json (WriteTubeTreeJSON) back into a TubeTree. */
TubeTree
ReadTruth(const std::string & path)
{
  std::ifstream in(path);
  if (!in)
  {
    throw std::runtime_error("cannot open " + path);
  }
  const nlohmann::json j = nlohmann::json::parse(in);
  TubeTree             tree;
  for (const auto & b : j.at("branches"))
  {
    std::vector<Point3> points;
    std::vector<double> radii;
    for (const auto & p : b.at("points"))
    {
      Point3 q;
      for (unsigned d = 0; d < 3; ++d)
        q[d] = p.at(d).get<double>();
      points.push_back(q);
      radii.push_back(p.at(3).get<double>());
    }
    tree.AddBranch(points, radii, b.value("closed", false));
  }
  TopologyCounts counts = tree.ComputeTopology();
  counts.Junctions = j.value("junctions", counts.Junctions);
  counts.Endpoints = j.value("endpoints", counts.Endpoints);
  counts.Components = j.value("components", counts.Components);
  tree.SetExpectedTopology(counts);
  return tree;
}

/** The knots of a log that fills an nx x ny x nz grid of `spacing` mm: the
 * pith along the grid's centre line, N knots rising along it (heights,
 * azimuths by the golden angle, angles 65-88 degrees, lengths 0.25-0.6 of
 * the log radius, base radii 4-12 mm, at least 2 mm apart). */
TubeTree
MakeLogKnots(const std::size_t size[3], double spacing, unsigned knots, std::vector<WoodKnot> & truth)
{
  WoodKnotsParameters p;
  p.NumberOfKnots = knots;
  p.LogRadius = 0.5 * spacing * static_cast<double>(std::min(size[0], size[1])) - 2.0;
  const double height = spacing * static_cast<double>(size[2]);
  p.MinimumAngle = 65.0;
  p.MaximumAngle = 88.0;
  p.MinimumLength = 0.25 * p.LogRadius;
  p.MaximumLength = 0.6 * p.LogRadius;
  p.PithRadius = 0.5;
  p.MinimumBaseRadius = 4.0;
  p.MaximumBaseRadius = 12.0;
  p.MinimumClearance = 2.0;
  // The highest knot rises by at most MaximumLength cos(65) and its cap.
  p.FirstHeight = 0.05 * height;
  const double top = height - p.MaximumLength * std::cos(65.0 * 3.14159265358979 / 180.0) - p.MaximumBaseRadius - 2.0;
  p.HeightStep = (top - p.FirstHeight) / std::max(1u, knots - 1);
  return MakeWoodKnots(p, truth);
}

/** Writes the log's mask as a gzip NRRD, 64 slices at a time. */
void
WriteLogMask(const TubeTree & tree, const std::size_t size[3], double spacing, const std::string & path)
{
  std::ofstream header(path, std::ios::binary);
  header << "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\nsizes: " << size[0] << " "
         << size[1] << " " << size[2] << "\nspace directions: (" << spacing << ",0,0) (0," << spacing << ",0) (0,0,"
         << spacing << ")\nspace origin: (" << -0.5 * spacing * (size[0] - 1.0) << ","
         << -0.5 * spacing * (size[1] - 1.0) << ",0)\nencoding: gzip\n\n";
  header.close();
  if (!header)
    throw std::runtime_error("cannot write " + path);
  gzFile out = gzopen(path.c_str(), "ab1");
  if (out == nullptr)
    throw std::runtime_error("cannot write " + path);
  constexpr std::size_t Slab = 64;
  for (std::size_t z0 = 0; z0 < size[2]; z0 += Slab)
  {
    VoxelizeOptions v;
    v.Spacing.Fill(spacing);
    v.ExplicitGeometry = true;
    v.Origin[0] = -0.5 * spacing * (size[0] - 1.0);
    v.Origin[1] = -0.5 * spacing * (size[1] - 1.0);
    v.Origin[2] = spacing * static_cast<double>(z0);
    v.Size = itk::Size<3>{ { size[0], size[1], std::min(Slab, size[2] - z0) } };
    const auto         slab = Voxelize(tree, v);
    const std::size_t  bytes = slab->GetBufferedRegion().GetNumberOfPixels();
    const auto *       data = slab->GetBufferPointer();
    for (std::size_t done = 0; done < bytes;)
    {
      const unsigned piece = static_cast<unsigned>(std::min<std::size_t>(bytes - done, 1u << 30));
      if (gzwrite(out, data + done, piece) != static_cast<int>(piece))
      {
        gzclose(out);
        throw std::runtime_error("cannot write " + path);
      }
      done += piece;
    }
  }
  if (gzclose(out) != Z_OK)
    throw std::runtime_error("cannot write " + path);
}
} // namespace

int
main(int argc, char ** argv)
{
  CLI::App app{ "Vessel-tree phantoms (make) and the score of a centerline graph on them (eval)" };
  app.require_subcommand(1);

  auto *              make = app.add_subcommand("make", "Write a tree phantom: PREFIX.nrrd, PREFIX.truth.json [, PREFIX.off]");
  std::string         kind = "murray", prefix;
  unsigned            seed = 1;
  double              noise = 0.0, gap = 1.0, root = 4.0;
  std::vector<double> spacing{ 0.5, 0.5, 0.5 };
  bool                rotate = false, mesh = false;
  std::size_t         branches = 300;
  make->add_option("--kind", kind, "murray, artery-vein, right-angle, knots or log (default murray)")
    ->check(CLI::IsMember({ "murray", "artery-vein", "right-angle", "knots", "log" }));
  std::vector<std::size_t> logSize{ 2048, 2048, 1024 };
  unsigned                 logKnots = 40;
  make->add_option("--size", logSize, "log: grid size (default 2048 2048 1024)")->expected(3);
  make->add_option("--knots", logKnots, "log: number of knots (default 40)");
  make->add_option("--out", prefix, "Output prefix")->required();
  make->add_option("--seed", seed, "Random seed of the tree and of the noise (default 1)");
  make->add_option("--noise", noise, "Boundary-noise flip probability on the boundary layer (default 0; try 0.3)");
  make->add_option("--spacing", spacing, "Voxel spacing, mm (default 0.5 0.5 0.5)")->expected(3);
  make->add_flag("--rotate", rotate, "Rotated image direction (0.3, -0.4, 0.5 rad about x, y, z)");
  make->add_option("--gap", gap, "artery-vein: wall gap, mm; 0 tangent, < 0 overlap (default 1)");
  make->add_option("--root", root, "murray: root radius, mm (default 4)");
  make->add_option("--branches", branches, "murray: maximum number of branches (default 300)");
  MurrayTreeParameters murray;
  make->add_option("--terminal", murray.TerminalRadius, "murray: terminal radius, mm (default 0.5)");
  make->add_option("--taper", murray.Taper, "murray: radius lost along each branch, fraction (default 0.05)");
  make->add_flag("--mesh", mesh, "Also write PREFIX.off, the marching-cubes surface of the mask");

  auto *      eval = app.add_subcommand("eval", "Score a centerline.json against a truth.json");
  std::string truthPath, graphPath, maskPath;
  bool        verbose = false;
  TreeMetricOptions options;
  eval->add_option("--truth", truthPath, "PREFIX.truth.json")->required();
  eval->add_option("--graph", graphPath, "tubevote's centerline.json")->required();
  eval->add_option("--mask", maskPath, "PREFIX.nrrd: also count the mask's connected components (face connectivity)");
  eval->add_option("--voxel", options.VoxelSize, "Voxel size, mm (default 0.5)");
  eval->add_option("--tolerance", options.Tolerance, "Match tolerance in local radii (default 0.5)");
  eval->add_option("--min-tolerance", options.MinimumTolerance, "Tolerance floor in voxels (default 0.5)");
  eval->add_option("--match-voxels", options.MatchVoxels, "Junction / end match radius floor, voxels (default 2)");
  eval->add_option("--junction-radii", options.JunctionRadii, "Junction match radius, parent radii (default 2)");
  eval->add_flag("--verbose", verbose, "Also print a table");
  CLI11_PARSE(app, argc, argv);

  try
  {
    if (*make && kind == "log")
    {
      const auto            start = std::chrono::steady_clock::now();
      std::vector<WoodKnot> knots;
      const std::size_t     size[3] = { logSize[0], logSize[1], logSize[2] };
      const TubeTree        tree = MakeLogKnots(size, spacing[0], logKnots, knots);
      WriteLogMask(tree, size, spacing[0], prefix + ".nrrd");
      std::ofstream truth(prefix + ".truth.json");
      WriteTubeTreeJSON(truth, tree, "knots");
      double minAngle = 90.0, maxAngle = 0.0;
      for (const auto & k : knots)
      {
        minAngle = std::min(minAngle, k.InsertionAngle);
        maxAngle = std::max(maxAngle, k.InsertionAngle);
      }
      std::cout << "kind log knots " << knots.size() << " size " << size[0] << "x" << size[1] << "x" << size[2]
                << " spacing " << spacing[0] << " angles " << minAngle << "-" << maxAngle << " min_radius "
                << tree.GetMinimumRadius() << " max_radius " << tree.GetMaximumRadius() << " total_s "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << std::endl;
      return 0;
    }
    if (*make)
    {
      const auto     start = std::chrono::steady_clock::now();
      TubeTree       tree;
      MurrayTreeStatistics stats;
      if (kind == "murray")
      {
        MurrayTreeParameters p = murray;
        p.Seed = seed;
        p.RootRadius = root;
        p.MaximumBranches = branches;
        tree = MakeMurrayTree(p, &stats);
      }
      else if (kind == "artery-vein")
      {
        ArteryVeinParameters p;
        p.Gap = gap;
        tree = MakeArteryVeinPair(p);
      }
      else if (kind == "knots")
      {
        std::vector<WoodKnot> knots; // 12 cones from the pith, radius 1 mm there, 5-15 mm at the end
        tree = MakeWoodKnots(WoodKnotsParameters(), knots);
      }
      else
      {
        tree = MakeRightAngleBranch();
      }
      const auto grown = std::chrono::steady_clock::now();
      VoxelizeOptions v;
      for (unsigned d = 0; d < 3; ++d)
        v.Spacing[d] = spacing[d];
      if (rotate)
        v.Direction = MakeRotation(0.3, -0.4, 0.5); // --rotate
      auto mask = Voxelize(tree, v);
      if (noise > 0.0)
        mask = AddBoundaryNoise(mask, noise, seed);
      const auto voxelized = std::chrono::steady_clock::now();
      auto       writer = itk::ImageFileWriter<MaskImageType>::New();
      writer->SetInput(mask);
      writer->SetFileName(prefix + ".nrrd");
      writer->SetUseCompression(true);
      writer->Update();
      std::ofstream truth(prefix + ".truth.json");
      WriteTubeTreeJSON(truth, tree, kind);
      std::size_t faces = 0;
      if (mesh)
      {
        const TriangleMesh surface = MakeMarchingCubesMesh(mask);
        faces = surface.faces.size();
        auto meshWriter = itk::MeshFileWriter<ITKMeshType>::New();
        meshWriter->SetInput(ToITKMesh(surface));
        meshWriter->SetFileName(prefix + ".off");
        meshWriter->Update();
      }
      const auto   done = std::chrono::steady_clock::now();
      const auto   size = mask->GetBufferedRegion().GetSize();
      const double seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); }(start, done);
      std::cout << "kind " << kind << " branches " << tree.GetNumberOfBranches() << " junctions "
                << tree.GetExpectedNumberOfJunctions() << " endpoints " << tree.GetExpectedNumberOfEndpoints()
                << " blocked_splits " << stats.BlockedSplits << " min_radius " << tree.GetMinimumRadius()
                << " max_radius " << tree.GetMaximumRadius() << " length " << tree.GetTotalLength() << " size "
                << size[0] << "x" << size[1] << "x" << size[2] << " foreground "
                << static_cast<std::size_t>(std::llround(MaskVolume(mask) / (spacing[0] * spacing[1] * spacing[2])))
                << " mask_components " << CountConnectedComponents(mask) << " mesh_faces " << faces << " tree_s "
                << std::chrono::duration<double>(grown - start).count() << " voxelize_s "
                << std::chrono::duration<double>(voxelized - grown).count() << " total_s " << seconds << std::endl;
      return 0;
    }
    const TubeTree truth = ReadTruth(truthPath);
    auto           graph = tubevote::ReadCenterlineGraphJSON(graphPath);
    MaskImageType::Pointer mask;
    if (!maskPath.empty())
    {
      mask = itk::ReadImage<MaskImageType>(maskPath);
    }
    const TreeMetrics m = EvaluateTree(*graph, truth, options, mask.GetPointer());
    std::cout << FormatTreeMetrics(m) << std::endl;
    if (verbose)
    {
      std::cout << FormatTreeMetricsTable(m);
    }
  }
  catch (const std::exception & e)
  {
    std::cerr << "tvTreeBench: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
