/*=========================================================================
 *  tvMakePhantom: writes the project's analytic phantoms to files, for the
 *  demo, the end-to-end tests, the bad-input corpus and the benchmarks.
 *
 *  tvMakePhantom SHAPE OUTPUT [--scale S] [--edge H] [--one-sided]
 *                [--noise SIGMA] [--holes N] [--flip all|random] [--seed K]
 *  SHAPE: cylinder, cone, bent, torus, ybranch, tree, helix.
 *  OUTPUT: .off/.obj/.vtk (mesh, via ITK's mesh writers), .xyz (oriented
 *  points, outward normals), .nrrd/.mha/.nii.gz (binary mask, spacing H).
 *  Also writes OUTPUT.truth.json: the axis polylines with radii.
 *=========================================================================*/
#include "tvSurfaceSampler.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvTubeTreeIO.h"
#include "tvVoxelize.h"

#include "itkImageFileWriter.h"
#include "itkMeshFileWriter.h"

#include <CLI/CLI.hpp>

#include <fstream>
#include <iomanip>
#include <iostream>

using namespace tubevote::testing;

namespace
{
TubeTree
Scaled(const std::string & shape, double s)
{
  if (shape == "cylinder")
    return TubeTree::MakeCylinder(30.0 * s, 2.0 * s);
  if (shape == "cone")
    return TubeTree::MakeCone(30.0 * s, 3.0 * s, 1.5 * s);
  if (shape == "bent")
    return TubeTree::MakeTorusArc(12.0 * s, 2.0 * s, 180.0);
  if (shape == "torus")
    return TubeTree::MakeTorus(12.0 * s, 2.0 * s);
  if (shape == "helix")
  {
    TubeTree::HelixParameters p;
    p.HelixRadius *= s;
    p.Pitch *= s;
    p.TubeRadius *= s;
    return TubeTree::MakeHelix(p);
  }
  if (shape == "ybranch")
  {
    TubeTree::YBranchParameters p;
    p.TrunkLength *= s;
    p.TrunkRadius *= s;
    p.DaughterLength *= s;
    p.DaughterRadius1 *= s;
    p.DaughterRadius2 *= s;
    return TubeTree::MakeYBranch(p);
  }
  if (shape == "tree")
  {
    TubeTree::BinaryTreeParameters p;
    for (auto & r : p.LevelRadii)
      r *= s;
    for (auto & l : p.LevelLengths)
      l *= s;
    return TubeTree::MakeBinaryTree(p);
  }
  throw std::invalid_argument("unknown shape '" + shape + "'");
}

bool
EndsWith(const std::string & s, const std::string & e)
{
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}
} // namespace

int
main(int argc, char ** argv)
{
  CLI::App    app{ "Writes an analytic TubeVote phantom" };
  std::string shape, output, flip;
  double      scale = 1.0, edge = 0.5, noise = 0.0;
  bool        oneSided = false;
  std::size_t holes = 0;
  unsigned    seed = 1;
  app.add_option("shape", shape, "cylinder, cone, bent, torus, ybranch, tree, helix")->required();
  app.add_option("output", output, "Output file")->required();
  app.add_option("--scale", scale, "Scale factor of the default sizes (default 1)");
  app.add_option("--edge", edge, "Mesh edge length, point spacing or voxel size, mm (default 0.5)");
  app.add_flag("--one-sided", oneSided, "Keep only the half seen from +y");
  app.add_option("--noise", noise, "Gaussian vertex noise sigma, mm");
  app.add_option("--holes", holes, "Number of holes (radius 1 x the largest tube radius)");
  app.add_option("--flip", flip, "Flip face orientation: all or random (half)");
  app.add_option("--seed", seed, "Random seed (default 1)");
  CLI11_PARSE(app, argc, argv);

  try
  {
    const TubeTree tree = Scaled(shape, scale);
    if (EndsWith(output, ".nrrd") || EndsWith(output, ".mha") || EndsWith(output, ".nii.gz"))
    {
      VoxelizeOptions v;
      v.Spacing.Fill(edge);
      v.Margin = 3.0 * edge;
      auto mask = Voxelize(tree, v);
      auto writer = itk::ImageFileWriter<itk::Image<unsigned char, 3>>::New();
      writer->SetInput(mask);
      writer->SetFileName(output);
      writer->SetUseCompression(true);
      writer->Update();
    }
    else if (EndsWith(output, ".xyz"))
    {
      SamplingOptions s;
      s.Spacing = edge;
      s.OneSided = oneSided;
      s.NumberOfHoles = holes;
      s.HoleRadius = tree.GetMaximumRadius();
      s.PositionNoiseSigma = noise;
      s.Seed = seed;
      std::ofstream out(output);
      out << std::setprecision(9) << "# x y z nx ny nz (outward normals), TubeVote phantom " << shape << "\n";
      for (const auto & p : SampleSurface(tree, s))
      {
        out << p.Position[0] << " " << p.Position[1] << " " << p.Position[2] << " " << -p.InwardNormal[0] << " "
            << -p.InwardNormal[1] << " " << -p.InwardNormal[2] << "\n";
      }
    }
    else
    {
      MeshOptions m;
      m.EdgeLength = edge;
      m.OneSided = oneSided;
      m.NumberOfHoles = holes;
      m.HoleRadius = tree.GetMaximumRadius();
      m.VertexNoiseSigma = noise;
      m.Seed = seed;
      TriangleMesh mesh = MakeTubeMesh(tree, m);
      if (flip == "all")
        FlipAllFaces(mesh);
      else if (flip == "random")
        FlipRandomFaces(mesh, 0.5, seed);
      auto writer = itk::MeshFileWriter<itk::Mesh<float, 3>>::New();
      writer->SetInput(ToITKMesh(mesh));
      writer->SetFileName(output);
      writer->Update();
    }
    std::ofstream truth(output + ".truth.json");
    WriteTubeTreeJSON(truth, tree, shape);
  }
  catch (const std::exception & e)
  {
    std::cerr << "tvMakePhantom: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
