/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMeshReaders_h
#define tvMeshReaders_h

// Private to TubeVoteIO (not installed): one reader per mesh format, each
// in its own file (tvMeshReader<Format>.cxx). ReadTriangleMesh()
// (tvMeshIO.cxx) checks that the file is readable and picks the reader by
// extension. Each reader parses the file, sets report->format and ends with
// BuildCheckedTriangleMesh() (tvMeshReaderCommon.h); all throw InputError
// with a one-line message naming the file.

#include "tvMeshIO.h"

#include <cstdint>
#include <string>

class vtkAlgorithm;

namespace tubevote
{
namespace detail
{
/** ASCII OFF, parsed here (in parallel chunks of records). */
TriangleMeshType::Pointer
ReadOFFMesh(const std::string & path, MeshReadReport * report);

/** PLY, ASCII or binary: header and body checked by tvPLYStructure, then
 * read by vtkPLYReader. */
TriangleMeshType::Pointer
ReadPLYMesh(const std::string & path, MeshReadReport * report);

/** STL, binary (by the size rule 84 + 50 n bytes, whatever the header) or
 * ASCII. \a fileSize: the file's size in bytes. */
TriangleMeshType::Pointer
ReadSTLMesh(const std::string & path, std::uintmax_t fileSize, MeshReadReport * report);

/** Wavefront OBJ: "v" and "f" lines. */
TriangleMeshType::Pointer
ReadOBJMesh(const std::string & path, MeshReadReport * report);

/** Legacy VTK POLYDATA, ASCII or BINARY, parsed here. */
TriangleMeshType::Pointer
ReadLegacyVTKMesh(const std::string & path, MeshReadReport * report);

/** VTK XML PolyData (.vtp), read by vtkXMLPolyDataReader. */
TriangleMeshType::Pointer
ReadVTPMesh(const std::string & path, MeshReadReport * report);

/** Runs a VTK reader of polydata whose file name is \a path, with VTK's
 * messages captured, and builds the mesh from its polygons and triangle
 * strips (vertex and line cells are ignored); a VTK error gives
 * "cannot read <format> file: <message>". Used by the PLY and VTP readers. */
TriangleMeshType::Pointer
ReadPolyDataMesh(vtkAlgorithm * reader, const std::string & path, const std::string & format,
                 MeshReadReport * report);
} // namespace detail
} // namespace tubevote

#endif
