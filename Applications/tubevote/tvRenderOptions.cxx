/*=========================================================================
 *  TubeVote command line: the checks of the rendering options, without VTK
 *  (tvRender.h). Built into the executable, which parses the options, and
 *  into the rendering module.
 *=========================================================================*/
#include "tvInputKind.h"
#include "tvRender.h"

#include <stdexcept>

namespace tubevote
{
void
ParseRenderSize(const std::string & text, RenderOptions & options)
{
  const auto x = Lower(text).find('x');
  int        w = 0, h = 0;
  try
  {
    if (x == std::string::npos)
      throw std::invalid_argument("");
    std::size_t used = 0;
    w = std::stoi(text.substr(0, x), &used);
    if (used != x)
      throw std::invalid_argument("");
    h = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1)
      throw std::invalid_argument("");
  }
  catch (const std::exception &)
  {
    throw std::invalid_argument("--size: expected WIDTHxHEIGHT in pixels (e.g. 1600x1200), got '" + text + "'");
  }
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
  {
    throw std::invalid_argument("--size: width and height must be 16..8192 pixels, got '" + text + "'");
  }
  options.width = w;
  options.height = h;
}

bool
IsRenderView(const std::string & view)
{
  for (const char * v : { "auto", "+x", "-x", "+y", "-y", "+z", "-z", "iso" })
    if (Lower(view) == v)
      return true;
  return false;
}
} // namespace tubevote
