/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvOutputTransaction.h"

#include "tvInputError.h"
#include "tvWriteError.h"

#include <cerrno>

#include <filesystem>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace tubevote
{
namespace fs = std::filesystem;

OutputTransaction::OutputTransaction(const std::string & outputDirectory)
  : m_OutputDirectory(outputDirectory.empty() ? std::string(".") : outputDirectory)
{
  std::error_code ec;
  if (fs::exists(m_OutputDirectory, ec))
  {
    if (!fs::is_directory(m_OutputDirectory, ec))
    {
      throw InputError(m_OutputDirectory, "output path exists and is not a folder");
    }
  }
  else if (!fs::create_directories(m_OutputDirectory, ec) || ec)
  {
    ThrowWriteError(m_OutputDirectory, ec.value(), "cannot create the output folder");
  }
  // Probe writability now rather than after a long computation.
  const fs::path probe = fs::path(m_OutputDirectory) / (".tvtmp-" + std::to_string(::getpid()) + ".probe");
  {
    errno = 0;
    std::ofstream out(probe);
    if (!out)
    {
      ThrowWriteError(m_OutputDirectory, errno, "the output folder is not writable");
    }
  }
  fs::remove(probe, ec);
}

OutputTransaction::~OutputTransaction()
{
  if (!m_Committed)
  {
    Abort();
  }
}

std::string
OutputTransaction::TemporaryPath(const std::string & fileName)
{
  if (fileName.empty() || fileName == "." || fileName == ".." || fileName.find('/') != std::string::npos ||
      fileName.find('\\') != std::string::npos)
  {
    throw InputError(fileName, "output file name must be a plain name without a folder");
  }
  if (m_Committed)
  {
    throw InputError(FinalPath(fileName), "output transaction already committed");
  }
  for (const auto & e : m_Entries)
  {
    if (e.FileName == fileName)
    {
      return e.Temporary;
    }
  }
  Entry e;
  e.FileName = fileName;
  e.Temporary = (fs::path(m_OutputDirectory) / (".tvtmp-" + std::to_string(::getpid()) + "." + fileName)).string();
  e.Final = FinalPath(fileName);
  m_Entries.push_back(e);
  return e.Temporary;
}

std::string
OutputTransaction::FinalPath(const std::string & fileName) const
{
  return (fs::path(m_OutputDirectory) / fileName).string();
}

void
OutputTransaction::Commit()
{
  if (m_Committed)
  {
    throw InputError(m_OutputDirectory, "output transaction committed twice");
  }
  std::error_code ec;
  for (const auto & e : m_Entries)
  {
    if (!fs::is_regular_file(e.Temporary, ec))
    {
      Abort();
      throw InputError(e.Final, "was never written (no temporary file), nothing was committed");
    }
    // A rename onto a folder (or any non-file) fails; find it before the
    // first rename so that the previous files stay untouched.
    if (fs::exists(fs::symlink_status(e.Final, ec)) && !fs::is_regular_file(e.Final, ec))
    {
      Abort();
      throw InputError(e.Final, "exists and is not a file, nothing was committed");
    }
  }
  for (const auto & e : m_Entries)
  {
    fs::rename(e.Temporary, e.Final, ec);
    if (ec)
    {
      Abort();
      ThrowWriteError(e.Final, ec.value(), "cannot move the new file into place");
    }
  }
  m_Committed = true;
}

void
OutputTransaction::Abort()
{
  std::error_code ec;
  for (const auto & e : m_Entries)
  {
    fs::remove(e.Temporary, ec); // a missing temporary is fine
  }
}

} // namespace tubevote
