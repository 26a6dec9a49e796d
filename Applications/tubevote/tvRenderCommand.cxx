/*=========================================================================
 *  TubeVote command line: `tubevote render` (see tvRenderCommand.h).
 *=========================================================================*/
#include "tvRenderCommand.h"

#include "tvCenterlineCommand.h"
#include "tvHeadless.h"
#include "tvOutputTransaction.h"
#include "tvInterrupt.h"

#include <vtkPolyData.h>

#include <filesystem>
#include <iostream>

namespace tubevote
{
namespace fs = std::filesystem;

CLI::App *
AddRenderCommand(CLI::App & app, RenderCommandOptions & o)
{
  CLI::App * c = app.add_subcommand(
    "render", "PNG picture of a surface (semi-transparent) and its centerline as tubes coloured by radius");
  c->footer("Examples:\n"
            "  tubevote render scan.off scan_tubevote/centerline.vtp -o scan.png\n"
            "  tubevote render mask.nrrd mask_tubevote/centerline.json -o mask.png --view -y --size 1200x900\n"
            "Without a display an Xvfb server is started for the run (package xvfb; TUBEVOTE_XVFB=never|always).");
  c->add_option("inputs", o.inputs,
                "[SURFACE] CENTERLINE: the surface (a mesh, a point cloud or a mask volume .nrrd/.nii.gz/...; "
                "optional) and the centerline (.vtp or centerline.json)")
    ->required()
    ->expected(1, 2);
  c->add_option("--output,-o", o.output, "Output PNG")->required();
  c->add_option("--view", o.render.view,
                "View direction: auto (across the principal plane of the centerline), +x -x +y -y (up +z), "
                "+z -z (up +y) or iso (default auto)")
    ->check(CLI::IsMember({ "auto", "+x", "-x", "+y", "-y", "+z", "-z", "iso" }));
  c->add_option("--azimuth", o.render.azimuth, "Then turn the camera about the vertical axis, degrees");
  c->add_option("--elevation", o.render.elevation, "Then turn the camera up or down, degrees");
  c->add_option("--size", o.size, "Picture size WIDTHxHEIGHT in pixels (default: 1200 high, as wide as the shape needs)");
  c->add_option("--opacity", o.render.surfaceOpacity, "Surface opacity, 0..1 (default 0.3; 0 hides the surface)")
    ->check(CLI::Range(0.0, 1.0));
  c->add_option("--tube-scale", o.render.tubeScale,
                "Tube radius as a fraction of the centerline radius (default 0.5; 1 = true radius)")
    ->check(CLI::PositiveNumber);
  c->add_option("--title", o.render.title, "Text at the top left (default: the file names)");
  c->add_flag("--no-colorbar", o.noColorBar, "No colour bar");
  c->add_option("--label", o.volume.label, "Mask volumes: the surface of this label (default: of every non-zero voxel)");
  c->add_option("--threshold", o.volume.threshold, "Volumes: iso-surface at this value (level sets, float images)");
  c->add_option("--inside", o.inside, "With --threshold: inside is below or above (default below)")
    ->check(CLI::IsMember({ "below", "above" }));
  c->add_flag("--quiet,-q", o.quiet, "Print nothing on success");
  return c;
}

int
RunRender(const RenderCommandOptions & options)
{
  RenderCommandOptions o = options;
  if (!o.size.empty())
  {
    try
    {
      ParseRenderSize(o.size, o.render);
    }
    catch (const std::invalid_argument & e)
    {
      throw UsageError(e.what());
    }
  }
  else
  {
    o.render.fitWidth = true; // height 1200, width from the shape
  }
  o.volume.insideBelow = o.inside == "below";
  o.render.colorBar = !o.noColorBar;
  const std::string surfacePath = o.inputs.size() == 2 ? o.inputs[0] : std::string();
  const std::string centerlinePath = o.inputs.back();
  if (fs::path(o.output).extension() != ".png" && fs::path(o.output).extension() != ".PNG")
  {
    throw UsageError("--output: the picture is a PNG, give a .png name (got '" + o.output + "')");
  }
  // Fail before reading large files when nothing can render.
  RequireOpenGL();
  vtkSmartPointer<vtkPolyData> surface;
  if (!surfacePath.empty())
  {
    surface = ReadSurfaceForRender(surfacePath, o.volume);
  }
  auto centerline = ReadCenterlineForRender(centerlinePath);
  if (o.render.title.empty() && options.render.title.empty())
  {
    o.render.title = surfacePath.empty() ? fs::path(centerlinePath).filename().string()
                                         : fs::path(surfacePath).filename().string() + " + " +
                                             fs::path(centerlinePath).filename().string();
  }

  const fs::path    target(o.output);
  OutputTransaction tx(target.parent_path().empty() ? "." : target.parent_path().string());
  const std::string tmp = tx.TemporaryPath(target.filename().string());
  RegisterTemporaryFile(tmp);
  RenderedView view;
  try
  {
    view = RenderPNG(surface, centerline, o.render, tmp);
  }
  catch (const std::invalid_argument & e)
  {
    throw UsageError(e.what());
  }
  tx.Commit();
  ClearTemporaryFiles();
  if (!o.quiet)
  {
    std::cout << "wrote " << o.output << " (" << view.width << "x" << view.height << ", view along ("
              << view.viewDirection[0] << ", " << view.viewDirection[1] << ", " << view.viewDirection[2]
              << "), radius " << view.radiusRange[0] << " .. " << view.radiusRange[1] << " mm)" << std::endl;
  }
  return 0;
}
} // namespace tubevote
