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
IsFaceIndexList(const PLYElement & element, const PLYProperty & property)
{
  return element.Name == "face" && property.IsList && (property.Name == "vertex_indices" || property.Name == "vertex_index");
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
        if (property.Size == 0)
        {
          throw InputError(path, "PLY header line " + std::to_string(lineNumber) + ": unknown type '" + type + "'");
        }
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
        std::vector<std::string> tokens;
        while (tokens.empty())
        {
          if (!std::getline(in, line))
          {
            throw InputError(path, "truncated PLY file: the file ends before " + ElementDescription(element, item));
          }
          std::istringstream words(line);
          std::string        t;
          while (words >> t)
          {
            tokens.push_back(t);
          }
        }
        std::size_t k = 0;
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
            if (IsFaceIndexList(element, property))
            {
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
      }
    }
    return;
  }
  const bool bigEndian = header.Format == "binary_big_endian";
  for (const auto & element : header.Elements)
  {
    for (long long item = 0; item < element.Count; ++item)
    {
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
        if (IsFaceIndexList(element, property))
        {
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
      if (pos > data.size())
      {
        throw InputError(path, "truncated PLY file: the file ends in " + ElementDescription(element, item));
      }
    }
  }
}

} // namespace detail
} // namespace tubevote
