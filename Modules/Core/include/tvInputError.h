/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvInputError_h
#define tvInputError_h

#include <stdexcept>
#include <string>

namespace tubevote
{
/** \class InputError
 * \brief Thrown for every bad-input case met by the TubeVote readers and
 * writers: missing, empty, truncated or unparsable files, non-finite
 * coordinates, out-of-range indices, unwritable output folders.
 *
 * what() is ONE line that names the file and the problem, e.g.
 * "mesh.off: face 12 references vertex 99 but the mesh has 40 vertices".
 * The command line prints it as is and exits with a failure code.
 *
 * \ingroup TubeVoteCore
 */
class InputError : public std::runtime_error
{
public:
  /** \a message: the full one-line message (no trailing newline). */
  explicit InputError(const std::string & message)
    : std::runtime_error(message)
  {}
  /** \a path: the offending file; \a problem: what is wrong with it. */
  InputError(const std::string & path, const std::string & problem)
    : std::runtime_error(path + ": " + problem)
  {}
};

/** \a text (a library's message, e.g. an itk::ExceptionObject's
 * description) as one line: line breaks become spaces, runs of spaces are
 * squeezed, ITK's "ITK ERROR: Class(0x...): " (which names no problem) is
 * dropped, and of NrrdIO's stack of "[nrrd] function: ..." only the last
 * message (the cause) is kept. */
inline std::string
OneLineMessage(std::string text)
{
  for (char & c : text)
  {
    if (c == '\n' || c == '\r' || c == '\t')
    {
      c = ' ';
    }
  }
  while (!text.empty() && text.back() == ' ')
  {
    text.pop_back();
  }
  for (const char * prefix : { "ITK ERROR: ", "itk::ERROR: " })
  {
    const auto at = text.find(prefix);
    const auto close = at == std::string::npos ? std::string::npos : text.find("): ", at);
    if (close != std::string::npos && text.find('(', at) < close)
    {
      text = text.substr(0, at) + text.substr(close + 3);
    }
  }
  // NrrdIO's error stack, "[nrrd] f: trouble [nrrd] g: <cause>": the cause.
  const auto nrrd = text.rfind("[nrrd] ");
  if (nrrd != std::string::npos)
  {
    text = text.substr(nrrd + 7);
    const auto colon = text.find(": ");
    if (colon != std::string::npos && text.find(' ') > colon)
    {
      text = text.substr(colon + 2);
    }
  }
  std::string squeezed;
  for (const char c : text)
  {
    if (!(c == ' ' && (squeezed.empty() || squeezed.back() == ' ')))
    {
      squeezed += c;
    }
  }
  return squeezed;
}
} // namespace tubevote

#endif
