/*=========================================================================
 *  TubeVote command line: the entry point of the rendering module
 *  (tvRenderModule.h).
 *=========================================================================*/
#include "tvHeadless.h"
#include "tvRenderModule.h"

extern "C" __attribute__((visibility("default"))) const tubevote::RenderModuleApi *
tubevote_render_module_api()
{
  static const tubevote::RenderModuleApi api{ tubevote::RenderModuleApiVersion, &tubevote::RequireOpenGL,
                                              &tubevote::ReadSurfaceForRender,  &tubevote::ReadCenterlineForRender,
                                              &tubevote::RenderPNG,             &tubevote::RenderRunPicture };
  return &api;
}
