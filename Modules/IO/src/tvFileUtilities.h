/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvFileUtilities_h
#define tvFileUtilities_h

// Private helpers of TubeVoteIO (not installed).

#include "tvInputError.h"
#include "tvWriteError.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace tubevote
{
namespace detail
{
/** Lower-case extension of \a path with its dot (".ply"), or "". */
inline std::string
LowerExtension(const std::string & path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/** Throws InputError unless \a path is an existing, readable, non-empty
 * regular file; returns its size in bytes. */
inline std::uintmax_t
CheckReadableFile(const std::string & path)
{
  std::error_code ec;
  const auto      status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
  {
    throw InputError(path, "file not found");
  }
  if (std::filesystem::is_directory(status))
  {
    throw InputError(path, "is a directory, not a file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
  {
    throw InputError(path, "cannot read file size (" + ec.message() + ")");
  }
  std::ifstream probe(path, std::ios::binary);
  if (!probe)
  {
    throw InputError(path, "cannot open file for reading");
  }
  if (size == 0)
  {
    throw InputError(path, "file is empty");
  }
  return size;
}

/** Reads the whole file as bytes. */
inline std::string
ReadWholeFile(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError(path, "cannot open file for reading");
  }
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/** Writes `text` to `path` (truncating); the error of ThrowWriteError
 * (disk full, missing folder, permission) if it cannot be opened or the
 * write fails. */
inline void
WriteWholeFile(const std::string & path, const std::string & text)
{
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
  {
    ThrowWriteError(path, errno, "cannot open the file for writing");
  }
  out << text;
  out.close();
  if (!out)
  {
    ThrowWriteError(path, errno, "the write failed");
  }
}
} // namespace detail
} // namespace tubevote

#endif
