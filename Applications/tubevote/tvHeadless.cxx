/*=========================================================================
 *  TubeVote command line: an OpenGL context without a screen (see
 *  tvHeadless.h for the reasons).
 *=========================================================================*/
#include "tvHeadless.h"

#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <X11/Xlib.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace tubevote
{
namespace
{
pid_t g_Xvfb = -1;

void
StopXvfb()
{
  if (g_Xvfb > 0)
  {
    ::kill(g_Xvfb, SIGTERM);
    int status = 0;
    ::waitpid(g_Xvfb, &status, 0);
    g_Xvfb = -1;
  }
}

bool
CanOpenDisplay(const char * name)
{
  if (name == nullptr || *name == '\0')
  {
    return false;
  }
  // Xlib prints "cannot open display" itself only through the caller; a
  // failed XOpenDisplay is silent.
  Display * display = ::XOpenDisplay(name);
  if (display == nullptr)
  {
    return false;
  }
  // VTK aborts the process when the display has no GLX: check it here.
  int        opcode = 0, event = 0, error = 0;
  const bool glx = ::XQueryExtension(display, "GLX", &opcode, &event, &error) != 0;
  ::XCloseDisplay(display);
  return glx;
}

std::string
FindInPath(const std::string & program)
{
  if (program.find('/') != std::string::npos)
  {
    return ::access(program.c_str(), X_OK) == 0 ? program : std::string();
  }
  const char * path = std::getenv("PATH");
  std::string  dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  dirs += ":/usr/bin"; // Debian's Xvfb, even with a reduced PATH
  std::size_t start = 0;
  while (start <= dirs.size())
  {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty())
    {
      const std::string candidate = dir + "/" + program;
      struct stat       st;
      if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      {
        return candidate;
      }
    }
    start = end + 1;
  }
  return std::string();
}

/** Starts Xvfb; on success sets DISPLAY and returns true. */
bool
StartXvfb(const std::string & server, std::string & message)
{
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
  {
    message = std::string("cannot create a pipe for Xvfb: ") + std::strerror(errno);
    return false;
  }
  // -noreset: otherwise the server resets when its last client (the probe
  // below) disconnects, a connection made during the reset fails, and VTK
  // aborts on a failed connection.
  // Everything the child needs is prepared before fork(): after it, only
  // async-signal-safe calls (the process may have worker threads).
  const std::string         fd = std::to_string(fds[1]);
  std::vector<std::string>  args = { server, "-displayfd", fd, "-screen", "0", "2048x2048x24", "-nolisten", "tcp",
                                        "-noreset" };
  std::vector<char *>       argv;
  for (auto & a : args)
  {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();

  const pid_t child = ::fork();
  if (child < 0)
  {
    message = std::string("cannot start Xvfb: fork failed: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return false;
  }
  if (child == 0)
  {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent)
    {
      ::_exit(127);
    }
    ::setpgid(0, 0);
    ::close(fds[0]);
    ::fcntl(fds[1], F_SETFD, 0); // keep the display pipe across exec
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0)
    {
      ::dup2(null, 0);
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  g_Xvfb = child;
  std::atexit(StopXvfb);

  // Xvfb writes "<number>\n" once it accepts connections.
  std::string number;
  bool        done = false;
  const int   timeoutMs = 20000;
  int         waited = 0;
  while (!done && waited < timeoutMs)
  {
    struct pollfd p = { fds[0], POLLIN, 0 };
    const int     r = ::poll(&p, 1, 200);
    if (r < 0 && errno == EINTR)
    {
      continue;
    }
    if (r == 0)
    {
      waited += 200;
      continue;
    }
    char       buffer[32];
    const auto n = ::read(fds[0], buffer, sizeof(buffer));
    if (n <= 0)
    {
      break; // Xvfb closed the pipe: it exited
    }
    for (ssize_t i = 0; i < n; ++i)
    {
      if (buffer[i] == '\n')
        done = true;
      else if (!done)
        number += buffer[i];
    }
  }
  ::close(fds[0]);
  if (!done || number.empty())
  {
    int   status = 0;
    pid_t gone = ::waitpid(child, &status, WNOHANG);
    if (gone == 0)
    {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      message = "Xvfb (" + server + ") did not report a display within " + std::to_string(timeoutMs / 1000) + " s";
    }
    else
    {
      message = "Xvfb (" + server + ") failed to start (exit status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)) +
                "); run `" + server + " -displayfd 1` to see why";
    }
    g_Xvfb = -1;
    return false;
  }
  const std::string display = ":" + number;
  ::setenv("DISPLAY", display.c_str(), 1);
  if (!CanOpenDisplay(display.c_str()))
  {
    message = "started Xvfb on " + display + " but cannot connect to it";
    StopXvfb();
    return false;
  }
  message = "no usable DISPLAY: rendering on a private Xvfb (" + display + ")";
  return true;
}

struct State
{
  bool        checked{ false };
  bool        ok{ false };
  std::string message;
};

State &
DisplayState()
{
  static State state;
  return state;
}

State &
OpenGLState()
{
  static State state;
  return state;
}
} // namespace

bool
EnsureDisplay(std::string * message)
{
  State & s = DisplayState();
  if (!s.checked)
  {
    s.checked = true;
    const char *      env = std::getenv("TUBEVOTE_XVFB");
    const std::string mode = env ? env : "";
    const char *      display = std::getenv("DISPLAY");
    if (mode != "always" && CanOpenDisplay(display))
    {
      s.ok = true;
      s.message = std::string("rendering offscreen on DISPLAY=") + display;
    }
    else if (mode == "never")
    {
      s.message = display && *display ? std::string("cannot open DISPLAY=") + display
                                      : std::string("no DISPLAY set (and TUBEVOTE_XVFB=never)");
    }
    else
    {
      const std::string server = FindInPath(mode.empty() || mode == "always" ? "Xvfb" : mode);
      if (server.empty())
      {
        s.message = std::string(display && *display ? "cannot open DISPLAY=" + std::string(display)
                                                    : std::string("no DISPLAY set")) +
                    " and no Xvfb found: install the `xvfb` and `libgl1-mesa-dri` packages "
                    "(apt-get install xvfb libgl1-mesa-dri), or run under `xvfb-run -a`";
      }
      else
      {
        s.ok = StartXvfb(server, s.message);
      }
    }
  }
  if (message)
  {
    *message = s.message;
  }
  return s.ok;
}

bool
EnsureOpenGL(std::string * message)
{
  State & s = OpenGLState();
  if (!s.checked)
  {
    s.checked = true;
    std::string why;
    if (!EnsureDisplay(&why))
    {
      s.message = why;
    }
    else
    {
      // SupportsOpenGL() creates a throw-away context; VTK reports a failure
      // on its output window, which would only repeat what we say.
      vtkOutputWindow * out = vtkOutputWindow::GetInstance();
      const int         previous = vtkObject::GetGlobalWarningDisplay();
      if (!std::getenv("TUBEVOTE_DEBUG_GL"))
        vtkObject::GlobalWarningDisplayOff();
      vtkNew<vtkRenderWindow> window;
      window->SetOffScreenRendering(1);
      const bool supported = window->SupportsOpenGL() != 0;
      vtkObject::SetGlobalWarningDisplay(previous);
      (void)out;
      if (supported)
      {
        s.ok = true;
        s.message = why;
      }
      else
      {
        const char * d = std::getenv("DISPLAY");
        s.message = std::string("cannot create an OpenGL 3.2 context on DISPLAY=") + (d ? d : "") +
                    " (" + why + "); install `libgl1-mesa-dri` (Mesa's software OpenGL) or use a display with GLX";
      }
    }
  }
  if (message)
  {
    *message = s.message;
  }
  return s.ok;
}

void
RequireOpenGL()
{
  std::string why;
  if (!EnsureOpenGL(&why))
  {
    throw std::runtime_error("cannot render: " + why);
  }
}
} // namespace tubevote
