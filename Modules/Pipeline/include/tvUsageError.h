/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvUsageError_h
#define tvUsageError_h

#include <stdexcept>
#include <string>

namespace tubevote
{
/** \class UsageError
 * \brief Thrown for a bad parameter of a run: a value out of range, a run
 * that would not fit in the memory budget, an option that the input kind
 * does not take.
 *
 * what() is one line naming the option as the command line spells it
 * (e.g. "--rmax must be a positive radius in mm, got -1"), so that the
 * command line prints it unchanged and exits with status 2.
 *
 * \sa InputError, RunPipeline
 * \ingroup TubeVotePipeline
 */
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace tubevote

#endif
