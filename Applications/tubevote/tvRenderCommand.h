/*=========================================================================
 *  TubeVote command line: `tubevote render`.
 *
 *  tubevote render [SURFACE] CENTERLINE -o out.png [--view V] [--size WxH]
 *=========================================================================*/
#ifndef tvRenderCommand_h
#define tvRenderCommand_h

#include "tvRender.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace tubevote
{
struct RenderCommandOptions
{
  std::vector<std::string> inputs; // [SURFACE] CENTERLINE
  std::string              output;
  std::string              size;
  std::string              inside{ "below" };
  bool                     quiet{ false };
  bool                     noColorBar{ false };
  RenderOptions            render;
  VolumeSurfaceOptions     volume;
};

/** Declares `render` on \a app and returns it. */
CLI::App *
AddRenderCommand(CLI::App & app, RenderCommandOptions & options);

/** Runs it (exceptions as RunCenterline: UsageError / InputError -> 2). */
int
RunRender(const RenderCommandOptions & options);
} // namespace tubevote

#endif
