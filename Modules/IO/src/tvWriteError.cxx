/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvWriteError.h"

#include "tvEnvironmentError.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <sys/statvfs.h>
#include <unistd.h>

namespace tubevote
{
namespace
{
/** The folder that must take the write: \a path itself if it is an
 * existing folder (a probe of the output folder), else its parent ("." for
 * a bare name). */
std::string
WrittenFolder(const std::string & path)
{
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
  {
    return path;
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

/** When the writer lost errno: the cause read from the file system, or 0. */
int
InspectFileSystem(const std::string & path)
{
  const std::string folder = WrittenFolder(path);
  std::error_code   ec;
  if (!std::filesystem::exists(folder, ec))
  {
    return ENOENT;
  }
  if (!std::filesystem::is_directory(folder, ec))
  {
    return ENOTDIR;
  }
  if (::access(folder.c_str(), W_OK) != 0)
  {
    return errno == EROFS ? EROFS : EACCES;
  }
  struct statvfs fs;
  if (::statvfs(folder.c_str(), &fs) == 0 && fs.f_bavail == 0)
  {
    return ENOSPC;
  }
  return 0;
}
} // namespace

void
ThrowWriteError(const std::string & path, int error, const std::string & what)
{
  // An ENOENT left over from an earlier call of the library is not the
  // cause when the folder exists: look at the file system instead.
  std::error_code ec;
  const bool      stale = error == ENOENT && std::filesystem::is_directory(WrittenFolder(path), ec);
  const int       cause = error != 0 && !stale ? error : InspectFileSystem(path);
  switch (cause)
  {
    case ENOSPC:
    case EDQUOT:
      throw EnvironmentError(path, "disk full (no space left on the device): free some space or write elsewhere "
                                   "(--output-dir)");
    case ENOENT:
      throw EnvironmentError(path, "the folder does not exist (removed during the run?): create it or write "
                                   "elsewhere (--output-dir)");
    case EACCES:
    case EPERM:
      throw EnvironmentError(path, "permission denied: write to a folder of yours (--output-dir)");
    case EROFS:
      throw EnvironmentError(path, "read-only file system: write to a writable folder (--output-dir)");
    case ENOTDIR:
      throw InputError(path, (what.empty() ? std::string() : what + ": ") +
                               "a part of the path is a file, not a folder: choose another output path");
    default:
      break;
  }
  std::string reason = what.empty() ? std::string(std::strerror(cause != 0 ? cause : EIO)) : what;
  throw EnvironmentError(path, "cannot write (" + reason + "): check the output folder and the disk");
}
} // namespace tubevote
