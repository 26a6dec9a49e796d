/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPLYStructure_h
#define tvPLYStructure_h

// Private to TubeVoteIO (not installed). VTK's PLY reader (vtkPLY, the
// old Greg Turk code) does not check that the body matches the header: on a
// truncated binary file it reads past the end and double-frees (abort). So
// the header is parsed here and the body walked once, element by element,
// before vtkPLYReader is called; a file that passes is safe for VTK.

#include <cstddef>
#include <string>
#include <vector>

namespace tubevote
{
namespace detail
{
struct PLYProperty
{
  std::string Name;
  bool        IsList{ false };
  int         CountSize{ 0 }; // bytes of the list count (lists only)
  bool        CountIsSigned{ false };
  int         Size{ 0 }; // bytes of the scalar, or of one list item
  bool        IsSigned{ false };
  bool        IsFloat{ false }; // float or double scalar, or list item
};

struct PLYElement
{
  std::string              Name;
  long long                Count{ 0 };
  std::vector<PLYProperty> Properties;
};

struct PLYHeader
{
  std::string             Format; // "ascii", "binary_little_endian", "binary_big_endian"
  std::vector<PLYElement> Elements;
  std::size_t             DataOffset{ 0 }; // first byte after "end_header\n"

  /** Count of the element \a name, 0 if absent. */
  long long
  Count(const std::string & name) const;
};

/** Parses the header; throws InputError on a wrong magic, an unknown format
 * or type, or a header without "end_header", and on a layout vtkPLYReader
 * cannot read safely: no "vertex" element or no x, y, z property in it,
 * only some of nx, ny, nz, a face element (with faces) without a
 * "vertex_indices"/"vertex_index" integer list, a list where VTK expects
 * one value (or the reverse), or a repeated element or property name. */
PLYHeader
ReadPLYHeader(const std::string & path);

/** Walks the body and throws InputError when it is shorter than the header
 * announces (truncated), a list count is negative, or a face vertex index
 * (face list property "vertex_indices"/"vertex_index") is out of range:
 * vtkPLYReader would read out of bounds (segfault) on such an index. Also
 * refuses a face of more than 255 vertices (VTK keeps an 8-bit count) and a
 * face "texcoord" list whose length is not twice the vertex count. */
void
CheckPLYBody(const std::string & path, const PLYHeader & header);

} // namespace detail
} // namespace tubevote

#endif
