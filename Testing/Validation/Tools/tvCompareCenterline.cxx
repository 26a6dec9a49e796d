/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  tvCompareCenterline: compares a tubevote centerline.json with a reference
 *  centerline (VTK polydata with a radius array, or SWC). See
 *  tvValidationCompare.h for the measures; used by Utilities/validate.sh.
 *=========================================================================*/
#include "itkCenterlineGraphMeasurements.h"
#include "tvValidationCompare.h"

#include <CLI/CLI.hpp>

#include <iostream>

int
main(int argc, char * argv[])
{
  CLI::App    app{ "Compare a tubevote centerline graph with a reference centerline" };
  std::string graphPath, referencePath;
  std::vector<double> scale{ 1.0, 1.0, 1.0 };
  double      radiusScale = 1.0;
  tubevote::validation::CompareOptions o;
  app.add_option("--graph", graphPath, "Our centerline.json")->required();
  app.add_option("--reference", referencePath,
                 "Reference (.vtp, .vtk with a radius array, or .swc); without it, only the topology is printed");
  app.add_option("--scale", scale, "Per-axis factors applied to the reference coordinates, e.g. -1 -1 1 (RAS -> LPS)")
    ->expected(3);
  app.add_option("--radius-scale", radiusScale, "Factor applied to the reference radii");
  app.add_option("--tolerance", o.Tolerance, "Recall tolerance, in reference radii (default 0.5)");
  app.add_option("--precision-tolerance", o.PrecisionTolerance, "Precision tolerance, in reference radii (default 0.5)");
  app.add_option("--min-radius", o.MinimumRadius, "Recall and radius error over reference radius >= this (mm)");
  app.add_option("--max-radius", o.MaximumRadius, "... and reference radius < this (mm; default: no limit)");
  app.add_option("--end-allowance", o.EndAllowance, "Beyond-the-end zone at free reference ends, in radii (default 2)");
  app.add_option("--step", o.Step, "Sampling step (default 0.2 x median reference radius)");
  CLI11_PARSE(app, argc, argv);
  try
  {
    auto graph = tubevote::ReadCenterlineGraphJSON(graphPath);
    // Topology and the tortuosity of the longest branch, always.
    const auto branches = itk::MeasureBranches(graph.GetPointer());
    double     longest = -1.0, tortuosity = std::numeric_limits<double>::quiet_NaN();
    for (const auto & b : branches)
      if (b.Length > longest)
      {
        longest = b.Length;
        tortuosity = b.Tortuosity;
      }
    if (referencePath.empty())
    {
      std::cout << "precision nan recall nan radius_error nan radius_median_error nan radius_bias nan components "
                << graph->GetNumberOfComponents() << " junctions " << graph->GetJunctions().size() << " endpoints "
                << graph->GetEndpoints().size() << " cycles " << graph->GetNumberOfCycles() << " vertices "
                << graph->GetNumberOfVertices() << " graph_length " << graph->GetTotalLength() << " branches "
                << branches.size() << " tortuosity " << tortuosity << std::endl;
      return 0;
    }
    auto ref = tubevote::validation::ReadReference(referencePath);
    tubevote::validation::TransformReference(ref, { scale[0], scale[1], scale[2] }, radiusScale);
    const auto c = tubevote::validation::Compare(*graph, ref, o);
    std::cout << c << " branches " << branches.size() << " tortuosity " << tortuosity << std::endl;
  }
  catch (const std::exception & e)
  {
    std::cerr << "tvCompareCenterline: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
