/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMeshReaderCommon_h
#define tvMeshReaderCommon_h

// Private to TubeVoteIO (not installed): what every mesh reader shares.
// The checks that turn parsed arrays into the triangle mesh (non-finite
// coordinates, face ids out of range, no faces, only degenerate faces) and
// their one-line messages live here once, so that every format reports the
// same problem in the same words; also the token helpers the text parsers
// use. The per-format readers are declared in tvMeshReaders.h.

#include "tvMeshIO.h"

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace tubevote
{
namespace detail
{
/** Faces as vertex-id lists (any size), the form most readers fill. */
using FaceList = std::vector<std::vector<long long>>;

/** Faces as one array of vertex ids and the offset of each face in it
 * (CSR), for the OFF reader: no allocation per face. Read like a FaceList
 * (size(), faces[f] with size(), [] and iteration). */
struct FaceArrays
{
  struct Face
  {
    const long long * first;
    std::size_t       count;
    std::size_t
    size() const
    {
      return count;
    }
    long long
    operator[](std::size_t k) const
    {
      return first[k];
    }
    const long long *
    begin() const
    {
      return first;
    }
    const long long *
    end() const
    {
      return first + count;
    }
  };
  std::vector<long long>   ids;
  std::vector<std::size_t> offsets{ 0 };

  std::size_t
  size() const
  {
    return offsets.size() - 1;
  }
  bool
  empty() const
  {
    return size() == 0;
  }
  Face
  operator[](std::size_t f) const
  {
    return Face{ ids.data() + offsets[f], offsets[f + 1] - offsets[f] };
  }
};

/** Checks the coordinates (finite, in the float range) and the ids (in
 * range), fan-triangulates, drops degenerate triangles and builds the mesh;
 * fills \a report's counts (its format is kept). Throws InputError naming
 * \a path. \a displayedIndexBase is added to vertex ids in messages (1 for
 * OBJ, whose files count vertices from 1). Instantiated for FaceList and
 * FaceArrays. */
template <typename TFaces>
TriangleMeshType::Pointer
BuildCheckedTriangleMesh(const std::vector<double> & points, const TFaces & faces, const std::string & path,
                         MeshReadReport * report, long long displayedIndexBase);

/** A coordinate as ostream prints it (error messages). */
std::string
FormatCoordinate(double v);

/** Splits \a line into whitespace-separated tokens. */
std::vector<std::string>
Tokens(const std::string & line);

/** The whole token as a number (strtod / strtoll, base 10); false if it
 * does not parse or (integers) is out of range. */
bool
ParseDouble(const std::string & token, double & value);
bool
ParseInteger(const std::string & token, long long & value);

/** The same for a view: std::from_chars, and the string versions for what
 * it does not take (a leading '+', hexadecimal), so both accept the same
 * tokens. Inline: the OFF reader calls them once per token. */
inline bool
ParseDouble(std::string_view token, double & value)
{
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec == std::errc() && result.ptr == token.data() + token.size())
  {
    return true;
  }
  return ParseDouble(std::string(token), value);
}

inline bool
ParseInteger(std::string_view token, long long & value)
{
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec == std::errc() && result.ptr == token.data() + token.size())
  {
    return true;
  }
  return ParseInteger(std::string(token), value);
}

/** \a token for an error message: at most 40 bytes, control bytes as '?'. */
std::string
Shown(const std::string & token);

/** ASCII lower case. */
std::string
Lower(std::string text);
} // namespace detail
} // namespace tubevote

#endif
