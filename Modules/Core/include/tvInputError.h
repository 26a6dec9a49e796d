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
} // namespace tubevote

#endif
