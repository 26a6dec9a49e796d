// Reads a centerline.json (written by `tubevote centerline` or the other
// examples) and prints the length and radius of every branch.
//   tvExampleBranchLengths centerline.json
#include "itkCenterlineGraphMeasurements.h"
#include "tvCenterlineGraphIO.h"

#include <cstdlib>
#include <iomanip>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " centerline.json" << std::endl;
    return EXIT_FAILURE;
  }
  try
  {
    // 1. Read the graph: vertices (position, radius, ...) and edges, in mm.
    itk::CenterlineGraph::Pointer graph = tubevote::ReadCenterlineGraphJSON(argv[1]);
    // 2. Branches are the chains between junctions and endpoints.
    const std::vector<itk::CenterlineGraph::VertexIdList> branches = graph->GetBranches();
    // 3. Per-branch measurements: length, radius, tortuosity, curvature, ...
    const std::vector<itk::BranchMeasurement> rows = itk::MeasureBranches(graph);

    std::cout << std::fixed << std::setprecision(2);
    double total = 0.0;
    for (std::size_t b = 0; b < branches.size(); ++b)
    {
      const double length = graph->GetPathLength(branches[b]); // same as rows[b].Length
      total += length;
      std::cout << "branch " << b << ": " << branches[b].size() << " vertices, length " << length
                << " mm, mean radius " << rows[b].MeanRadius << " mm, tortuosity " << rows[b].Tortuosity << "\n";
    }
    std::cout << branches.size() << " branches, total length " << total << " mm" << std::endl;
    return branches.empty() ? EXIT_FAILURE : EXIT_SUCCESS;
  }
  catch (const std::exception & e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
