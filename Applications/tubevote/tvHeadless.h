/*=========================================================================
 *  TubeVote command line: an OpenGL context without a screen.
 *
 *  Debian's VTK 9.1 renders through X11/GLX only (no OSMesa, no EGL build:
 *  vtkRenderingOpenGLConfigure.h has VTK_USE_X and neither
 *  VTK_OPENGL_HAS_OSMESA nor VTK_OPENGL_HAS_EGL), so an offscreen picture
 *  still needs an X server. When there is no usable DISPLAY, TubeVote starts
 *  its own private Xvfb (package `xvfb`; GLX there is Mesa's llvmpipe from
 *  `libgl1-mesa-dri`) as a child process:
 *
 *    Xvfb -displayfd <fd> -screen 0 2048x2048x24 -nolisten tcp -noreset
 *
 *  `-displayfd` makes Xvfb choose a free display number itself and write it
 *  to the pipe once it accepts connections, so there is no guessing of
 *  display numbers, no lock-file race and no polling. The child is in its
 *  own process group (Ctrl-C reaches TubeVote, whose handler exits), gets
 *  SIGTERM when TubeVote dies in any way (PR_SET_PDEATHSIG, so also on
 *  _exit and SIGKILL), and is stopped and reaped at normal exit.
 *
 *  This is done in-process (not by re-running the command under
 *  `xvfb-run -a`) so that it works the same for the CLI and for tests that
 *  render in their own process, keeps the exit status, signals and stdin of
 *  the command, and needs no xauth.
 *
 *  Environment: TUBEVOTE_XVFB=never  never start Xvfb (use DISPLAY or fail);
 *               TUBEVOTE_XVFB=always start Xvfb even when DISPLAY works;
 *               TUBEVOTE_XVFB=/path/to/Xvfb  that server binary;
 *               TUBEVOTE_DEBUG_GL=1  show VTK's messages of the OpenGL probe.
 *=========================================================================*/
#ifndef tvHeadless_h
#define tvHeadless_h

#include <string>

namespace tubevote
{
/** Makes sure DISPLAY names an X server with GLX this process can open
 * (VTK aborts the process otherwise): the given one if it works, else a private Xvfb child (see above). Idempotent: the
 * first answer is cached. Returns false with the reason in \a message when
 * there is no display and none can be started; on success \a message says
 * which display is used. */
bool
EnsureDisplay(std::string * message = nullptr);

/** EnsureDisplay(), then checks that VTK can create an OpenGL 3.2 context
 * there (vtkRenderWindow::SupportsOpenGL). Cached like EnsureDisplay(). */
bool
EnsureOpenGL(std::string * message = nullptr);

/** Throws std::runtime_error with the reason when EnsureOpenGL() fails. */
void
RequireOpenGL();
} // namespace tubevote

#endif
