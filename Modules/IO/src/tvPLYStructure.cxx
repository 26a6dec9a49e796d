/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPLYStructure.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"
#include "tvVTKErrorCapture.h"

#include <sstream>

namespace tubevote
{
namespace detail
{
namespace
{
/** Size in bytes of a PLY scalar type, 0 if unknown. */
int
TypeSize(const std::string & type, bool & isSigned)
{
  isSigned = !(type[0] == 'u');
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
  {
    return 1;
  }
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
  {
    return 2;
  }
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32")
  {
    return 4;
  }
  if (type == "double" || type == "float64")
  {
    return 8;
  }
  return 0;
}

bool
IsFloatType(const std::string & type)
{
  return type == "float" || type == "double" || type == "float32" || type == "float64";
}

bool
IsFaceIndexList(const PLYElement & element, const PLYProperty & property)
{
  return element.Name == "face" && property.IsList && (property.Name == "vertex_indices" || property.Name == "vertex_index");
}

bool
IsFaceTexcoordList(const PLYElement & element, const PLYProperty & property)
{
  return element.Name == "face" && property.IsList && property.Name == "texcoord";
}

const PLYProperty *
FindProperty(const PLYElement & element, const std::string & name)
{
  for (const auto & p : element.Properties)
  {
    if (p.Name == name)
    {
      return &p;
    }
  }
  return nullptr;
}

// vtkPLYReader (VTK 9.1) looks properties up by name and trusts what it
// finds; each rule below stops a crash found by fuzzing or by reading its
// code:
//  - a "vertex" element without x, y or z: the reader logs "Cannot read
//    geometry", closes the file and carries on with the freed PlyFile
//    (segfault in vtkPLY::find_element; tvFuzzPointCloudReader, x q z);
//  - a "face" element without a "vertex_indices"/"vertex_index" list: the
//    face's vertex pointer is never set and the reader frees stack garbage
//    (bad-free; tvFuzzMeshReader, "vertex_i&ndices");
//  - a property the reader stores as a scalar declared as a list (or the
//    reverse): vtkPLY writes a pointer (or a count) into a field of another
//    size (stack overflow, or a bad free);
//  - two elements or two properties with one name: the reader and this
//    check would look at different ones.
void
CheckPLYLayout(const std::string & path, const PLYHeader & header)
{
  for (std::size_t i = 0; i < header.Elements.size(); ++i)
  {
    const PLYElement & e = header.Elements[i];
    for (std::size_t j = 0; j < i; ++j)
    {
      if (header.Elements[j].Name == e.Name)
      {
        throw InputError(path, "PLY header declares element '" + OneLine(e.Name) + "' twice");
      }
    }
    for (std::size_t a = 0; a < e.Properties.size(); ++a)
    {
      for (std::size_t b = 0; b < a; ++b)
      {
        if (e.Properties[a].Name == e.Properties[b].Name)
        {
          throw InputError(path, "PLY element '" + OneLine(e.Name) + "' declares property '" +
                                   OneLine(e.Properties[a].Name) + "' twice");
        }
      }
    }
  }
  const PLYElement * vertex = nullptr;
  const PLYElement * face = nullptr;
  for (const auto & e : header.Elements)
  {
    vertex = e.Name == "vertex" ? &e : vertex;
    face = e.Name == "face" ? &e : face;
  }
  if (vertex == nullptr)
  {
    throw InputError(path, "PLY file has no 'vertex' element");
  }
  for (const char * name : { "x", "y", "z" })
  {
    if (FindProperty(*vertex, name) == nullptr)
    {
      throw InputError(path, std::string("PLY vertex element has no '") + name +
                               "' property (x, y and z are required)");
    }
  }
  const int normals = (FindProperty(*vertex, "nx") != nullptr) + (FindProperty(*vertex, "ny") != nullptr) +
                      (FindProperty(*vertex, "nz") != nullptr);
  if (normals != 0 && normals != 3)
  {
    std::string present;
    for (const char * name : { "nx", "ny", "nz" })
    {
      if (FindProperty(*vertex, name) != nullptr)
      {
        present += (present.empty() ? "" : ", ") + std::string(name);
      }
    }
    throw InputError(path, "PLY vertex element has normal propert" + std::string(normals == 1 ? "y " : "ies ") +
                             present + " but not all of nx, ny, nz (give all three or none)");
  }
  for (const char * name : { "x", "y", "z", "nx", "ny", "nz", "u", "v", "texture_u", "texture_v", "red", "green",
                             "blue", "alpha", "diffuse_red", "diffuse_green", "diffuse_blue", "intensity" })
  {
    const PLYProperty * p = FindProperty(*vertex, name);
    if (p != nullptr && p->IsList)
    {
      throw InputError(path, std::string("PLY vertex property '") + name + "' is a list; a single value is expected");
    }
  }
  if (face == nullptr || face->Count == 0)
  {
    return;
  }
  const PLYProperty * indices = FindProperty(*face, "vertex_indices");
  const PLYProperty * index = FindProperty(*face, "vertex_index");
  if (indices != nullptr && index != nullptr)
  {
    throw InputError(path, "PLY face element has both 'vertex_indices' and 'vertex_index'");
  }
  indices = indices != nullptr ? indices : index;
  if (indices == nullptr)
  {
    throw InputError(path, "PLY face element has no 'vertex_indices' property (the list of each face's vertices)");
  }
  if (!indices->IsList)
  {
    throw InputError(path, "PLY face property '" + indices->Name + "' is not a list");
  }
  if (indices->IsFloat)
  {
    throw InputError(path, "PLY face property '" + indices->Name + "' has a floating-point type; vertex ids are integers");
  }
  for (const char * name : { "intensity", "red", "green", "blue", "alpha" })
  {
    const PLYProperty * p = FindProperty(*face, name);
    if (p != nullptr && p->IsList)
    {
      throw InputError(path, std::string("PLY face property '") + name + "' is a list; a single value is expected");
    }
  }
  const PLYProperty * texcoord = FindProperty(*face, "texcoord");
  if (texcoord != nullptr && !texcoord->IsList)
  {
    throw InputError(path, "PLY face property 'texcoord' is not a list");
  }
}

/** Per face: the vertex list must fit VTK's 8-bit count, and a "texcoord"
 * list must hold 2 values per vertex (VTK reads it so). */
void
CheckFaceLists(const std::string & path, const PLYElement & element, long long item, long long indexCount,
               long long texcoordCount)
{
  if (element.Name != "face")
  {
    return;
  }
  if (indexCount > 255)
  {
    throw InputError(path, "face " + std::to_string(item) + " has " + std::to_string(indexCount) +
                             " vertices; PLY faces of more than 255 vertices are not supported");
  }
  if (texcoordCount >= 0 && texcoordCount != 2 * indexCount)
  {
    throw InputError(path, "face " + std::to_string(item) + " has " + std::to_string(indexCount) + " vertices but " +
                             std::to_string(texcoordCount) + " texcoord values (2 per vertex expected)");
  }
}

void
CheckFaceIndex(const std::string & path, long long face, long long index, long long numberOfVertices)
{
  if (index < 0 || index >= numberOfVertices)
  {
    throw InputError(path,
                     "face " + std::to_string(face) + " references vertex " + std::to_string(index) +
                       " but the mesh has " + std::to_string(numberOfVertices) + " vertices");
  }
}

/** Integer of \a size bytes at \a bytes, with the file's byte order. */
long long
DecodeInteger(const char * bytes, int size, bool isSigned, bool bigEndian)
{
  unsigned long long value = 0;
  for (int b = 0; b < size; ++b)
  {
    const int shift = bigEndian ? (size - 1 - b) : b;
    value |= static_cast<unsigned long long>(static_cast<unsigned char>(bytes[b])) << (8 * shift);
  }
  if (isSigned && size < 8 && (value >> (8 * size - 1)) != 0)
  {
    return static_cast<long long>(value) - (1LL << (8 * size));
  }
  return static_cast<long long>(value);
}

std::string
ElementDescription(const PLYElement & element, long long item)
{
  return element.Name + " " + std::to_string(item) + " of " + std::to_string(element.Count);
}
} // namespace

long long
PLYHeader::Count(const std::string & name) const
{
  for (const auto & e : Elements)
  {
    if (e.Name == name)
    {
      return e.Count;
    }
  }
  return 0;
}

PLYHeader
ReadPLYHeader(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  std::string   line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r')
  {
    line.pop_back();
  }
  if (line != "ply")
  {
    throw InputError(path, "not a PLY file (it does not start with 'ply')");
  }
  PLYHeader   header;
  std::size_t lineNumber = 1;
  while (std::getline(in, line))
  {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    // vtkPLY splits header lines on spaces and tabs only, and a header it
    // cannot parse makes vtkPLYReader dereference a null file: refuse any
    // other control byte (a NUL ends its line, a \v would join two words).
    for (const char c : line)
    {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
      {
        throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": control character (byte " +
                                 std::to_string(static_cast<int>(static_cast<unsigned char>(c))) + ")");
      }
    }
    if (line.size() > 4000)
    {
      throw InputError(path, "PLY header line " + std::to_string(lineNumber) + " is longer than 4000 characters");
    }
    std::istringstream words(line);
    std::string        keyword;
    words >> keyword;
    if (keyword == "end_header")
    {
      header.DataOffset = static_cast<std::size_t>(in.tellg());
      if (header.Format.empty())
      {
        throw InputError(path, "PLY header has no 'format' line");
      }
      for (const auto & e : header.Elements)
      {
        if (e.Count > 0 && e.Properties.empty())
        {
          throw InputError(path, "PLY element '" + e.Name + "' has no properties");
        }
      }
      CheckPLYLayout(path, header);
      return header;
    }
    if (keyword == "format")
    {
      words >> header.Format;
      if (header.Format != "ascii" && header.Format != "binary_little_endian" && header.Format != "binary_big_endian")
      {
        throw InputError(path, "unknown PLY format '" + header.Format + "'");
      }
    }
    else if (keyword == "element")
    {
      PLYElement element;
      if (!(words >> element.Name >> element.Count) || element.Count < 0)
      {
        throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": bad element line");
      }
      header.Elements.push_back(element);
    }
    else if (keyword == "property")
    {
      if (header.Elements.empty())
      {
        throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": property before any element");
      }
      PLYProperty property;
      std::string type;
      words >> type;
      bool isSigned = false;
      if (type == "list")
      {
        std::string countType, itemType;
        words >> countType >> itemType >> property.Name;
        property.IsList = true;
        property.CountSize = TypeSize(countType, property.CountIsSigned);
        property.Size = TypeSize(itemType, isSigned);
        property.IsSigned = isSigned;
        property.IsFloat = IsFloatType(itemType);
        if (property.CountSize == 0 || property.Size == 0 || countType == "float" || countType == "double" ||
            countType == "float32" || countType == "float64")
        {
          throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": bad list property types");
        }
      }
      else
      {
        words >> property.Name;
        property.Size = TypeSize(type, isSigned);
        property.IsSigned = isSigned;
        property.IsFloat = IsFloatType(type);
        if (property.Size == 0)
        {
          throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": unknown type '" + type + "'");
        }
      }
      if (property.Name.find("vertex_index") != std::string::npos && property.Name != "vertex_index" &&
          property.Name != "vertex_indices")
      {
        // See the body check: vtkPLY rewrites "vertex_index" inside words.
        throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": property name '" +
                                 OneLine(property.Name) + "' (only 'vertex_index' or 'vertex_indices' may hold 'vertex_index')");
      }
      if (property.Name.empty())
      {
        throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": property without a name");
      }
      header.Elements.back().Properties.push_back(property);
    }
    else if (keyword != "comment" && keyword != "obj_info")
    {
      // vtkPLY's header parser fails on other lines and vtkPLYReader then
      // dereferences a null file (segfault), so refuse them here.
      throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": unknown keyword '" +
                               OneLine(keyword) + "'");
    }
  }
  throw InputError(path, "truncated PLY header (no 'end_header')");
}

void
CheckPLYBody(const std::string & path, const PLYHeader & header)
{
  const std::string data = ReadWholeFile(path);
  std::size_t       pos = header.DataOffset;
  const long long   numberOfVertices = header.Count("vertex");
  if (header.Format == "ascii")
  {
    std::istringstream in(data.substr(std::min(pos, data.size())));
    std::string        line;
    for (const auto & element : header.Elements)
    {
      for (long long item = 0; item < element.Count; ++item)
      {
        // Split the line exactly as vtkPLY's get_words does (fgets into a
        // 4096-byte buffer, words separated by spaces and tabs only, one
        // element per line, no blank line skipped): it indexes the words
        // without checking their count, so fewer words than properties, a
        // NUL byte (which ends the line for it) or a split long line crash
        // it (strtod on a null word; found by fuzzing).
        if (!std::getline(in, line))
        {
          throw InputError(path, "truncated PLY file: the file ends before " + ElementDescription(element, item));
        }
        if (!line.empty() && line.back() == '\r')
        {
          line.pop_back();
        }
        if (line.find('\0') != std::string::npos)
        {
          throw InputError(path, "PLY text body: NUL byte in " + ElementDescription(element, item));
        }
        // vtkPLY rewrites "vertex_index" to "vertex_indices" in every line it
        // reads, data lines included, and a data word holding it ends up
        // splitting the line wrongly (segfault in strtod; found by fuzzing).
        if (line.find("vertex_index") != std::string::npos)
        {
          throw InputError(path, "PLY text body: unexpected word 'vertex_index' in " + ElementDescription(element, item));
        }
        if (line.size() > 4000)
        {
          throw InputError(path, "PLY text body: the line of " + ElementDescription(element, item) +
                                   " is longer than 4000 characters");
        }
        std::vector<std::string> tokens;
        for (std::size_t b = 0; b < line.size();)
        {
          const std::size_t e = std::min(line.find_first_of(" \t", b), line.size());
          if (e > b)
          {
            tokens.push_back(line.substr(b, e - b));
          }
          b = e + 1;
        }
        if (tokens.empty())
        {
          throw InputError(path, "PLY text body: blank line where " + ElementDescription(element, item) +
                                   " was expected (one element per line)");
        }
        std::size_t k = 0;
        long long   indexCount = 0;
        long long   texcoordCount = -1;
        for (const auto & property : element.Properties)
        {
          if (k >= tokens.size())
          {
            throw InputError(path, "truncated PLY file: missing values in " + ElementDescription(element, item));
          }
          if (property.IsList)
          {
            char *          end = nullptr;
            const long long n = std::strtoll(tokens[k].c_str(), &end, 10);
            if (*end != '\0' || n < 0)
            {
              throw InputError(path, "bad list length '" + tokens[k] + "' in " + ElementDescription(element, item));
            }
            if (k + 1 + static_cast<std::size_t>(n) > tokens.size())
            {
              throw InputError(path, "truncated PLY file: missing values in " + ElementDescription(element, item));
            }
            if (IsFaceTexcoordList(element, property))
            {
              texcoordCount = n;
            }
            if (IsFaceIndexList(element, property))
            {
              indexCount = n;
              for (long long j = 0; j < n; ++j)
              {
                const std::string & token = tokens[k + 1 + static_cast<std::size_t>(j)];
                const long long     index = std::strtoll(token.c_str(), &end, 10);
                if (*end != '\0')
                {
                  throw InputError(path, "bad vertex index '" + token + "' in " + ElementDescription(element, item));
                }
                CheckFaceIndex(path, item, index, numberOfVertices);
              }
            }
            k += 1 + static_cast<std::size_t>(n);
          }
          else
          {
            ++k;
          }
        }
        CheckFaceLists(path, element, item, indexCount, texcoordCount);
      }
    }
    return;
  }
  const bool bigEndian = header.Format == "binary_big_endian";
  for (const auto & element : header.Elements)
  {
    for (long long item = 0; item < element.Count; ++item)
    {
      long long indexCount = 0;
      long long texcoordCount = -1;
      for (const auto & property : element.Properties)
      {
        if (!property.IsList)
        {
          pos += static_cast<std::size_t>(property.Size);
          continue;
        }
        if (pos + static_cast<std::size_t>(property.CountSize) > data.size())
        {
          throw InputError(path, "truncated PLY file: the file ends in " + ElementDescription(element, item));
        }
        const long long count = DecodeInteger(&data[pos], property.CountSize, property.CountIsSigned, bigEndian);
        if (count < 0)
        {
          throw InputError(path, "negative list length in " + ElementDescription(element, item));
        }
        pos += static_cast<std::size_t>(property.CountSize);
        const std::size_t listBytes = static_cast<std::size_t>(count) * static_cast<std::size_t>(property.Size);
        if (pos + listBytes > data.size())
        {
          throw InputError(path, "truncated PLY file: the file ends in " + ElementDescription(element, item));
        }
        if (IsFaceTexcoordList(element, property))
        {
          texcoordCount = count;
        }
        if (IsFaceIndexList(element, property))
        {
          indexCount = count;
          for (long long j = 0; j < count; ++j)
          {
            const long long index =
              DecodeInteger(&data[pos + static_cast<std::size_t>(j * property.Size)], property.Size, property.IsSigned,
                            bigEndian);
            CheckFaceIndex(path, item, index, numberOfVertices);
          }
        }
        pos += listBytes;
      }
      CheckFaceLists(path, element, item, indexCount, texcoordCount);
      if (pos > data.size())
      {
        throw InputError(path, "truncated PLY file: the file ends in " + ElementDescription(element, item));
      }
    }
  }
}

} // namespace detail
} // namespace tubevote
