/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  tubevote._core: the pybind11 extension under the Python package. It
 *  builds a PipelineInput from numpy arrays or a file (the CLI's readers),
 *  calls tubevote::RunPipeline with the GIL released, and hands back the
 *  result; the files are written by the IO module's WriteRunFiles() and
 *  WriteRunMaps(), as the CLI writes them. Errors carry the CLI's one-line
 *  messages: InputError, UsageError, itk::ExceptionObject -> ValueError,
 *  EnvironmentError (disk full, a missing or unwritable folder) -> OSError,
 *  a run over the memory budget and std::bad_alloc -> MemoryError.
 *=========================================================================*/
#include "itkImportImageContainer.h"
#include "itkProcessObject.h"
#include "tvInputKind.h"
#include "tvMemoryBudget.h"
#include "tvEnvironmentError.h"
#include "tvInputError.h"
#include "tvIsotropicResampling.h"
#include "tvMeshIO.h"
#include "tvOutputTransaction.h"
#include "tvRunRecord.h"
#include "tvPipeline.h"
#include "tvPointCloudIO.h"
#include "tvRunOutputs.h"
#include "tvUsageError.h"
#include "tvVolumeInput.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace py = pybind11;

namespace tubevote
{
namespace
{
/** The CLI's one-line form of a message (tvMain.cxx): line breaks become
 * spaces, runs of spaces one. */
std::string
OneLine(const std::string & message)
{
  std::string squeezed;
  for (char c : NameStagedFilesAsFinal(message)) // a staged file by the name it was to have
  {
    if (c == '\n' || c == '\r' || c == '\t')
      c = ' ';
    if (!(c == ' ' && !squeezed.empty() && squeezed.back() == ' '))
      squeezed += c;
  }
  while (!squeezed.empty() && squeezed.back() == ' ')
    squeezed.pop_back();
  return squeezed;
}

/** Thrown (on the Python side: raised) as MemoryError. */
struct MemoryRefusal : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/** Rethrows the current C++ exception as the Python exception of its kind. */
[[noreturn]] void
RaiseAsPython(std::exception_ptr error)
{
  try
  {
    std::rethrow_exception(error);
  }
  catch (const py::error_already_set &)
  {
    throw;
  }
  catch (const py::builtin_exception &)
  {
    throw;
  }
  catch (const UsageError & e)
  {
    const std::string message = OneLine(e.what());
    if (message.find("memory budget") != std::string::npos)
    {
      PyErr_SetString(PyExc_MemoryError, message.c_str());
      throw py::error_already_set();
    }
    throw py::value_error(message);
  }
  catch (const EnvironmentError & e)
  {
    // Disk full, a missing or unwritable folder: the machine, not the data.
    PyErr_SetString(PyExc_OSError, OneLine(e.what()).c_str());
    throw py::error_already_set();
  }
  catch (const InputError & e)
  {
    throw py::value_error(OneLine(e.what()));
  }
  catch (const itk::ProcessAborted &)
  {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw py::value_error(OneLine(e.GetDescription()));
  }
  catch (const std::bad_alloc &)
  {
    PyErr_SetString(PyExc_MemoryError, "out of memory: lower max_memory's budget or use a coarser grid_step");
    throw py::error_already_set();
  }
}

// ---------------------------------------------------------------- parameters

double
Number(const py::dict & d, const char * key, double fallback)
{
  if (!d.contains(key) || d[key].is_none())
    return fallback;
  return d[key].cast<double>();
}

itk::Vector<double, 3>
Vector3(const py::handle & value, const char * what)
{
  const auto v = value.cast<std::vector<double>>();
  if (v.size() != 3)
    throw py::value_error(std::string(what) + " must have 3 values (x, y, z), got " + std::to_string(v.size()));
  itk::Vector<double, 3> out;
  for (unsigned k = 0; k < 3; ++k)
    out[k] = v[k];
  return out;
}

/** PipelineParameters from the keyword arguments (names and values checked
 * by the Python layer: snake_case CLI options, strings as the CLI's). */
PipelineParameters
ToParameters(const py::dict & d)
{
  PipelineParameters p;
  p.rmax = Number(d, "rmax", p.rmax);
  p.gridStep = Number(d, "grid_step", p.gridStep);
  p.confidenceThreshold = Number(d, "confidence_threshold", p.confidenceThreshold);
  if (d.contains("min_accumulation"))
    p.minimumAccumulation = d["min_accumulation"].cast<unsigned>();
  if (d.contains("orientation"))
  {
    const auto o = d["orientation"].cast<std::string>();
    p.orientation = o == "winding"   ? NormalOrientation::Winding
                    : o == "outward" ? NormalOrientation::Outward
                    : o == "inward"  ? NormalOrientation::Inward
                                     : NormalOrientation::Auto;
  }
  p.normalSmoothing = Number(d, "normal_smoothing", p.normalSmoothing);
  p.sampleSpacing = Number(d, "sample_spacing", p.sampleSpacing);
  p.dilation = Number(d, "dilation", p.dilation);
  p.geodesicInterval = Number(d, "geodesic_interval", p.geodesicInterval);
  if (d.contains("start_rule"))
    p.startRule = d["start_rule"].cast<std::string>() == "radius" ? GraphStartRule::MaximumRadius
                                                                  : GraphStartRule::MaximumAccumulation;
  if (d.contains("cleanup"))
    p.cleanup = d["cleanup"].cast<bool>();
  if (d.contains("refine"))
    p.refinement = d["refine"].cast<bool>();
  p.spurFactor = Number(d, "spur_length", p.spurFactor);
  p.gapFactor = Number(d, "bridge_gap", p.gapFactor);
  p.gapAngle = Number(d, "bridge_angle", p.gapAngle);
  p.minLength = Number(d, "min_length", p.minLength);
  if (d.contains("reference_axis"))
    p.referenceAxis = Vector3(d["reference_axis"], "reference_axis");
  p.label = Number(d, "label", p.label);
  p.threshold = Number(d, "threshold", p.threshold);
  if (d.contains("inside"))
    p.insideBelow = d["inside"].cast<std::string>() == "below";
  p.sigma = Number(d, "sigma", p.sigma);
  if (d.contains("native_grid"))
    p.nativeGrid = d["native_grid"].cast<bool>();
  if (d.contains("threads"))
    p.threads = d["threads"].cast<unsigned>();
  p.memoryBudget = Number(d, "max_memory", p.memoryBudget);
  if (d.contains("maps"))
    p.keepMaps = d["maps"].cast<bool>();
  return p;
}

// ---------------------------------------------------------------- the run

/** A finished run: its input (the mesh and grid the writers need), the
 * parameters and the result. */
struct Run
{
  PipelineInput      input;
  PipelineParameters parameters;
  PipelineResult     result;
};

/** Runs `work` on a thread of its own while this one, holding the GIL
 * every 100 ms, polls Python's signal handlers: on Ctrl-C (or any handler
 * raising) the pipeline is aborted and the Python error is raised once the
 * thread has stopped. The GIL is released meanwhile. */
template <typename TWork>
void
RunInterruptibly(PipelineMonitor * monitor, TWork && work)
{
  std::exception_ptr error;
  std::atomic<bool>  done{ false };
  bool               interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread            worker([&]() {
      try
      {
        work();
      }
      catch (...)
      {
        error = std::current_exception();
      }
      done = true;
    });
    unsigned tick = 0;
    while (!done)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (++tick % 5 != 0 || interrupted)
        continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0)
      {
        interrupted = true; // the Python error stays set
        monitor->AbortPipeline();
      }
    }
    worker.join();
  }
  if (interrupted)
    throw py::error_already_set(); // KeyboardInterrupt (or the handler's error)
  if (error)
    RaiseAsPython(error);
}

std::shared_ptr<Run>
Execute(std::function<void(Run &)> makeInput, const py::dict & kwargs)
{
  auto run = std::make_shared<Run>();
  run->parameters = ToParameters(kwargs);
  auto monitor = PipelineMonitor::New();
  RunInterruptibly(monitor.GetPointer(), [&]() {
    VerifyPipelineParameters(run->parameters);
    makeInput(*run);
    if (monitor->GetAbortPipeline())
      throw itk::ProcessAborted(__FILE__, __LINE__);
    run->result = RunPipeline(run->input, run->parameters, monitor.GetPointer());
  });
  return run;
}

// ---------------------------------------------------------------- inputs

/** Wraps `array` ([z, y, x], C-contiguous, kept alive by the caller) as an
 * itk::Image without copying the voxels. */
template <typename TPixel>
PipelineInput
VolumeInputFromBuffer(void * buffer, const std::array<std::size_t, 3> & shape, const std::array<double, 3> & spacing,
                      const std::array<double, 3> & origin, const std::array<double, 9> & direction,
                      const PipelineParameters & parameters, const std::string & name)
{
  using ImageType = itk::Image<TPixel, 3>;
  auto                          image = ImageType::New();
  typename ImageType::SizeType  size;
  typename ImageType::SpacingType itkSpacing;
  typename ImageType::PointType itkOrigin;
  typename ImageType::DirectionType itkDirection;
  for (unsigned k = 0; k < 3; ++k)
  {
    size[k] = static_cast<itk::SizeValueType>(shape[2 - k]);
    itkSpacing[k] = spacing[k];
    itkOrigin[k] = origin[k];
    for (unsigned j = 0; j < 3; ++j)
      itkDirection(k, j) = direction[3 * k + j];
  }
  image->SetRegions(typename ImageType::RegionType(size));
  image->SetSpacing(itkSpacing);
  image->SetOrigin(itkOrigin);
  image->SetDirection(itkDirection);
  auto container = ImageType::PixelContainer::New();
  const auto n = static_cast<itk::SizeValueType>(size[0] * size[1] * size[2]);
  // The numpy buffer itself, not owned: not freed with the container.
  container->SetImportPointer(static_cast<TPixel *>(buffer), n, false);
  image->SetPixelContainer(container);
  return MakeVolumeInput(image.GetPointer(), parameters, name);
}

void
CheckGeometry(const std::array<double, 3> & spacing, const std::array<double, 3> & origin,
              const std::array<double, 9> & direction)
{
  auto text = [](const double * v, unsigned n) {
    std::ostringstream s;
    s << "(";
    for (unsigned k = 0; k < n; ++k)
      s << (k ? ", " : "") << v[k];
    s << ")";
    return s.str();
  };
  for (double s : spacing)
    if (!(std::isfinite(s) && s > 0.0))
      throw py::value_error("spacing must be 3 positive finite numbers (x, y, z), got " + text(spacing.data(), 3));
  for (double o : origin)
    if (!std::isfinite(o))
      throw py::value_error("origin must be 3 finite numbers (x, y, z), got " + text(origin.data(), 3));
  const auto & d = direction;
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
                     d[2] * (d[3] * d[7] - d[4] * d[6]);
  bool finite = true;
  for (double v : d)
    finite = finite && std::isfinite(v);
  if (!finite || !(std::abs(det) > 1e-12))
    throw py::value_error("direction must be an invertible 3x3 matrix of finite numbers, got " + text(d.data(), 9));
}

std::shared_ptr<Run>
CenterlineVolume(py::array mask, std::array<double, 3> spacing, std::array<double, 3> origin,
                 std::array<double, 9> direction, const std::string & name, py::dict kwargs)
{
  if (mask.ndim() != 3)
    throw py::value_error("the volume is " + std::to_string(mask.ndim()) +
                          "-D; a 3-D array indexed [z, y, x] is needed");
  CheckGeometry(spacing, origin, direction);
  const char kind = mask.dtype().kind();
  const auto itemsize = mask.dtype().itemsize();
  if (!(kind == 'b' || kind == 'i' || kind == 'u' || kind == 'f') || (kind == 'f' && itemsize != 4 && itemsize != 8))
    throw py::type_error("the volume's dtype " + std::string(py::str(mask.dtype())) +
                         " is not supported: use a bool, integer or float array");
  const bool isFloat = kind == 'f';
  if (isFloat && (!kwargs.contains("threshold") || kwargs["threshold"].is_none()) &&
      (!kwargs.contains("label") || kwargs["label"].is_none()))
    throw py::value_error(name + ": a floating-point image needs threshold=X (and inside='below'|'above')");
  // C-contiguous in the array's own dtype: a view, else (strided, Fortran
  // order, non-native byte order) one copy.
  py::array contiguous = py::array::ensure(mask, py::array::c_style);
  if (!contiguous)
    throw py::error_already_set();
  if (!contiguous.dtype().is(mask.dtype()) && !contiguous.dtype().equal(mask.dtype()))
    throw py::type_error("cannot read the volume's dtype");
  if (!(contiguous.dtype().byteorder() == '=' || contiguous.dtype().byteorder() == '|'))
    contiguous = py::array::ensure(contiguous.attr("astype")(contiguous.dtype().attr("newbyteorder")("=")),
                                   py::array::c_style);
  std::array<std::size_t, 3> shape;
  for (int k = 0; k < 3; ++k)
  {
    shape[k] = static_cast<std::size_t>(contiguous.shape(k));
    if (shape[k] == 0)
      throw py::value_error(name + ": the volume is empty (shape has a zero)");
  }
  // ITK only reads it: read-only arrays are taken too.
  void * buffer = const_cast<void *>(contiguous.data());
  auto make = [buffer, shape, spacing, origin, direction, name, kind, itemsize](Run & run) {
    const auto & p = run.parameters;
#define TV_VOLUME(T) run.input = VolumeInputFromBuffer<T>(buffer, shape, spacing, origin, direction, p, name)
    if (kind == 'b' || (kind == 'u' && itemsize == 1))
      TV_VOLUME(uint8_t);
    else if (kind == 'i' && itemsize == 1)
      TV_VOLUME(int8_t);
    else if (kind == 'u' && itemsize == 2)
      TV_VOLUME(uint16_t);
    else if (kind == 'i' && itemsize == 2)
      TV_VOLUME(int16_t);
    else if (kind == 'u' && itemsize == 4)
      TV_VOLUME(uint32_t);
    else if (kind == 'i' && itemsize == 4)
      TV_VOLUME(int32_t);
    else if (kind == 'u' && itemsize == 8)
      TV_VOLUME(uint64_t);
    else if (kind == 'i' && itemsize == 8)
      TV_VOLUME(int64_t);
    else if (kind == 'f' && itemsize == 4)
      TV_VOLUME(float);
    else
      TV_VOLUME(double);
#undef TV_VOLUME
  };
  // `contiguous` (a reference held here) keeps the buffer alive during the run.
  return Execute(make, kwargs);
}

std::shared_ptr<Run>
CenterlineMesh(py::array_t<double, py::array::c_style | py::array::forcecast> vertices,
               py::array_t<long long, py::array::c_style | py::array::forcecast> faces, const std::string & name,
               py::dict kwargs)
{
  if (vertices.ndim() != 2 || vertices.shape(1) != 3)
    throw py::value_error("vertices must be an N x 3 array");
  if (faces.ndim() != 2 || faces.shape(1) < 3)
    throw py::value_error("faces must be an M x 3 array of vertex indices");
  std::vector<double> points(vertices.data(), vertices.data() + vertices.size());
  const auto          columns = static_cast<std::size_t>(faces.shape(1));
  std::vector<std::vector<long long>> polygons(static_cast<std::size_t>(faces.shape(0)));
  const long long *                   f = faces.data();
  for (std::size_t i = 0; i < polygons.size(); ++i)
    polygons[i].assign(f + i * columns, f + (i + 1) * columns);
  auto make = [points = std::move(points), polygons = std::move(polygons), name](Run & run) {
    MeshReadReport report;
    const auto     mesh = BuildTriangleMesh(points, polygons, name, &report);
    run.input = MakeMeshInput(mesh.GetPointer(), name);
    if (report.numberOfDegenerateFaces > 0)
      run.input.notes.push_back("skipped " + std::to_string(report.numberOfDegenerateFaces) + " degenerate faces");
  };
  return Execute(make, kwargs);
}

std::vector<std::array<double, 3>>
Rows3(const py::array_t<double, py::array::c_style | py::array::forcecast> & a, const char * what)
{
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + " must be an N x 3 array");
  std::vector<std::array<double, 3>> rows(static_cast<std::size_t>(a.shape(0)));
  const double *                     d = a.data();
  for (std::size_t i = 0; i < rows.size(); ++i)
    rows[i] = { d[3 * i], d[3 * i + 1], d[3 * i + 2] };
  return rows;
}

std::shared_ptr<Run>
CenterlinePoints(py::array_t<double, py::array::c_style | py::array::forcecast> points, py::object normals,
                 const std::string & name, py::dict kwargs)
{
  auto xyz = Rows3(points, "points");
  std::vector<std::array<double, 3>> n;
  if (!normals.is_none())
  {
    n = Rows3(normals.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(), "normals");
    if (n.size() != xyz.size())
      throw py::value_error("normals must have one row per point: " + std::to_string(n.size()) + " normals for " +
                            std::to_string(xyz.size()) + " points");
  }
  auto make = [xyz = std::move(xyz), n = std::move(n), name](Run & run) {
    const auto cloud = BuildPointCloud(xyz, n, name);
    run.input = MakePointCloudInput(cloud.GetPointer(), !n.empty(), name);
  };
  return Execute(make, kwargs);
}

std::shared_ptr<Run>
CenterlineFile(const std::string & path, py::dict kwargs)
{
  auto make = [path](Run & run) {
    namespace fs = std::filesystem;
    if (!fs::exists(path))
      throw InputError(path, "no such file");
    if (fs::is_directory(path))
      throw InputError(path, "is a folder, not a file");
    // The classification by extension the CLI uses (tvInputKind.h, IO).
    const PipelineInputKind kind = ClassifyInput(path);
    if (kind != PipelineInputKind::Volume && !(run.parameters.rmax > 0.0))
      throw UsageError("--rmax R (the largest tube radius, mm) is required for meshes and point clouds");
    if (kind == PipelineInputKind::Mesh)
    {
      MeshReadReport report;
      const auto     mesh = ReadTriangleMesh(path, &report);
      run.input = MakeMeshInput(mesh.GetPointer(), path);
      if (report.numberOfDegenerateFaces > 0)
        run.input.notes.push_back("skipped " + std::to_string(report.numberOfDegenerateFaces) + " degenerate faces");
      return;
    }
    if (kind == PipelineInputKind::PointCloud)
    {
      PointCloudReadReport report;
      const auto           cloud = ReadPointCloud(path, &report);
      run.input = MakePointCloudInput(cloud.GetPointer(), report.hasNormals, path);
      return;
    }
    run.input = ReadVolumeInput(path, run.parameters, "threshold=X (and inside='below'|'above')");
  };
  return Execute(make, kwargs);
}

// ---------------------------------------------------------------- outputs

template <typename T>
py::array_t<T>
Column(const std::vector<T> & values)
{
  py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

const char *
EndTypeName(itk::BranchEndType type)
{
  switch (type)
  {
    case itk::BranchEndType::Junction:
      return "junction";
    case itk::BranchEndType::Cycle:
      return "cycle";
    default:
      return "endpoint";
  }
}

py::dict
BranchTable(const Run & run)
{
  const auto &             rows = run.result.branches;
  std::vector<long long>   id, component, label, start, end, vertices;
  std::vector<std::string> startType, endType;
  std::vector<double>      length, chord, tortuosity, meanR, minR, maxR, startR, endR, meanK, maxK, dx, dy, dz, angle;
  std::vector<bool>        closed;
  for (const auto & m : rows)
  {
    id.push_back(static_cast<long long>(m.Id));
    component.push_back(static_cast<long long>(m.ComponentId));
    label.push_back(m.Label);
    start.push_back(static_cast<long long>(m.StartVertex));
    end.push_back(static_cast<long long>(m.EndVertex));
    startType.emplace_back(EndTypeName(m.StartType));
    endType.emplace_back(EndTypeName(m.EndType));
    length.push_back(m.Length);
    chord.push_back(m.ChordLength);
    tortuosity.push_back(m.Tortuosity);
    meanR.push_back(m.MeanRadius);
    minR.push_back(m.MinimumRadius);
    maxR.push_back(m.MaximumRadius);
    startR.push_back(m.StartRadius);
    endR.push_back(m.EndRadius);
    meanK.push_back(m.MeanCurvature);
    maxK.push_back(m.MaximumCurvature);
    dx.push_back(m.ChordDirection[0]);
    dy.push_back(m.ChordDirection[1]);
    dz.push_back(m.ChordDirection[2]);
    angle.push_back(m.AngleToReferenceAxis);
    vertices.push_back(static_cast<long long>(m.NumberOfVertices));
    closed.push_back(m.Closed);
  }
  py::array_t<bool> closedArray(static_cast<py::ssize_t>(closed.size()));
  for (std::size_t i = 0; i < closed.size(); ++i)
    closedArray.mutable_data()[i] = closed[i];
  py::dict t;
  t["id"] = Column(id);
  t["component"] = Column(component);
  t["label"] = Column(label);
  t["start_vertex"] = Column(start);
  t["end_vertex"] = Column(end);
  t["start_type"] = py::array(py::cast(startType));
  t["end_type"] = py::array(py::cast(endType));
  t["length_mm"] = Column(length);
  t["chord_mm"] = Column(chord);
  t["tortuosity"] = Column(tortuosity);
  t["mean_radius_mm"] = Column(meanR);
  t["min_radius_mm"] = Column(minR);
  t["max_radius_mm"] = Column(maxR);
  t["start_radius_mm"] = Column(startR);
  t["end_radius_mm"] = Column(endR);
  t["mean_curvature_per_mm"] = Column(meanK);
  t["max_curvature_per_mm"] = Column(maxK);
  t["direction_x"] = Column(dx);
  t["direction_y"] = Column(dy);
  t["direction_z"] = Column(dz);
  t["angle_deg"] = Column(angle);
  t["vertices"] = Column(vertices);
  t["closed"] = closedArray;
  return t;
}

py::dict
ComponentTable(const Run & run)
{
  std::vector<long long> id, label, vertices, edges, branches, junctions, endpoints, cycles;
  std::vector<double>    length, minX, minY, minZ, maxX, maxY, maxZ, volume;
  for (const auto & c : run.result.components)
  {
    id.push_back(static_cast<long long>(c.Id));
    label.push_back(c.Label);
    vertices.push_back(static_cast<long long>(c.NumberOfVertices));
    edges.push_back(static_cast<long long>(c.NumberOfEdges));
    branches.push_back(static_cast<long long>(c.NumberOfBranches));
    junctions.push_back(static_cast<long long>(c.NumberOfJunctions));
    endpoints.push_back(static_cast<long long>(c.NumberOfEndpoints));
    cycles.push_back(static_cast<long long>(c.NumberOfCycles));
    length.push_back(c.TotalLength);
    minX.push_back(c.BoundingBoxMinimum[0]);
    minY.push_back(c.BoundingBoxMinimum[1]);
    minZ.push_back(c.BoundingBoxMinimum[2]);
    maxX.push_back(c.BoundingBoxMaximum[0]);
    maxY.push_back(c.BoundingBoxMaximum[1]);
    maxZ.push_back(c.BoundingBoxMaximum[2]);
    volume.push_back(c.Volume);
  }
  py::dict t;
  t["id"] = Column(id);
  t["label"] = Column(label);
  t["vertices"] = Column(vertices);
  t["edges"] = Column(edges);
  t["branches"] = Column(branches);
  t["junctions"] = Column(junctions);
  t["endpoints"] = Column(endpoints);
  t["cycles"] = Column(cycles);
  t["length_mm"] = Column(length);
  t["bbox_min_x"] = Column(minX);
  t["bbox_min_y"] = Column(minY);
  t["bbox_min_z"] = Column(minZ);
  t["bbox_max_x"] = Column(maxX);
  t["bbox_max_y"] = Column(maxY);
  t["bbox_max_z"] = Column(maxZ);
  t["volume_mm3"] = Column(volume);
  return t;
}

/** A map as a read-only numpy view [z, y, x] of the image's buffer (no
 * copy; the view keeps the image alive), with its geometry. */
template <typename TPixel>
py::object
MapView(const typename itk::Image<TPixel, 3>::ConstPointer & image)
{
  if (!image)
    return py::none();
  const auto  size = image->GetBufferedRegion().GetSize();
  auto *      holder = new typename itk::Image<TPixel, 3>::ConstPointer(image);
  py::capsule owner(holder, [](void * p) { delete static_cast<typename itk::Image<TPixel, 3>::ConstPointer *>(p); });
  py::array_t<TPixel> array({ static_cast<py::ssize_t>(size[2]), static_cast<py::ssize_t>(size[1]),
                              static_cast<py::ssize_t>(size[0]) },
                            image->GetBufferPointer(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  py::list spacing, origin, direction;
  for (unsigned k = 0; k < 3; ++k)
  {
    spacing.append(image->GetSpacing()[k]);
    origin.append(image->GetOrigin()[k]);
    py::list row;
    for (unsigned j = 0; j < 3; ++j)
      row.append(image->GetDirection()(k, j));
    direction.append(row);
  }
  return py::make_tuple(array, py::tuple(spacing), py::tuple(origin), direction);
}

py::dict
Summary(const Run & run)
{
  const auto &  s = run.result.summary;
  const auto &  g = *run.result.graph;
  py::dict      d;
  d["input_kind"] = s.kind == PipelineInputKind::Mesh ? "mesh" : s.kind == PipelineInputKind::PointCloud ? "points" : "volume";
  d["vertices"] = g.GetNumberOfVertices();
  d["edges"] = g.GetNumberOfEdges();
  d["branches"] = run.result.branches.size();
  d["junctions"] = g.GetJunctions().size();
  d["endpoints"] = g.GetEndpoints().size();
  d["components"] = g.GetNumberOfComponents();
  d["cycles"] = g.GetNumberOfCycles();
  d["total_length"] = g.GetTotalLength();
  d["points"] = s.numberOfPoints;
  d["grid_step"] = s.gridStep;
  d["rmax"] = s.rmax;
  d["rmax_estimated"] = s.rmaxEstimated;
  d["accumulation_distance"] = s.accumulationDistance;
  d["normal_smoothing"] = s.normalSmoothing;
  d["sample_spacing"] = s.sampleSpacing;
  d["dilation"] = s.dilation;
  d["geodesic_interval"] = s.geodesicInterval;
  d["grid_size"] = py::make_tuple(s.gridSize[0], s.gridSize[1], s.gridSize[2]);
  d["centerline_voxels"] = s.centerlineVoxels;
  d["minimum_component_size"] = s.minimumComponentSize;
  d["maximum_number_of_components"] = s.maximumNumberOfComponents;
  d["components_extracted"] = s.componentsExtracted;
  d["components_dropped_by_size"] = s.componentsDroppedBySize;
  d["components_dropped_by_length"] = s.componentsDroppedByLength;
  d["gaps_bridged"] = s.gapsBridged;
  d["spurs_pruned"] = s.spursPruned;
  d["junctions_merged"] = s.junctionsMerged;
  d["foreground_mask"] = s.foregroundMask;
  d["sheet_vertices_removed"] = s.sheetVerticesRemoved;
  d["foreground_bridges"] = s.foregroundBridges;
  d["surface_bridges"] = s.surfaceBridges;
  d["surface_centered_vertices"] = s.surfaceCenteredVertices;
  d["recovered_branches"] = s.recoveredBranches;
  d["mesh_inside_mask"] = s.meshInsideMask;
  d["vertices_moved"] = s.verticesMoved;
  d["median_displacement"] = s.medianDisplacement;
  d["estimated_peak_bytes"] = s.estimatedPeakBytes;
  d["memory_budget"] = s.memoryBudget;
  d["notes"] = s.notes;
  py::dict times;
  for (const auto & t : s.stepTimes)
    times[py::str(t.first)] = t.second;
  d["step_times"] = times;
  return d;
}

/** The CLI's output folder (WriteRunFiles, WriteRunMaps), staged and put in
 * place at once (OutputTransaction, OutputScope::Folder). */
void
Write(const Run & run, const std::string & folder, const std::string & inputName, bool maps, const std::string & runId,
      const std::string & inputPath)
{
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    try
    {
      CheckRunId(runId);
      OutputTransaction tx(folder, OutputScope::Folder, runId);
      RunOutputPaths    paths;
      paths.thickness = tx.TemporaryPath("thickness.vtp");
      paths.graphVTP.push_back(tx.TemporaryPath("centerline.vtp"));
      paths.json = tx.TemporaryPath("centerline.json");
      paths.markups.push_back(tx.TemporaryPath("centerline.mrk.json"));
      paths.swc = tx.TemporaryPath("centerline.swc");
      paths.branches = tx.TemporaryPath("branches.csv");
      paths.components = tx.TemporaryPath("components.csv");
      if (maps)
      {
        // A volume's maps lie on the grid it voted on (tvIsotropicResampling.h).
        const VolumeImageType::Pointer voteGrid = VoteGrid(run.input, run.parameters);
        const itk::ImageBase<3> *      grid = voteGrid.GetPointer();
        WriteRunMaps(run.result.maps, grid, tx.TemporaryPath("accumulation.nrrd"),
                     tx.TemporaryPath("confidence.nrrd"), tx.TemporaryPath("radius.nrrd"), tx.GetRunId());
      }
      GraphFileMetadata metadata = MakeRunMetadata(run.result, run.parameters, inputName);
      metadata.run = MakeRunRecord(tx.GetRunId(), inputPath); // arrays: no path, no checksum
      metadata.run.inputName = inputName;
      WriteRunFiles(run.input, run.result, metadata, paths);
      tx.Commit();
    }
    catch (...)
    {
      error = std::current_exception();
    }
  }
  if (error)
    RaiseAsPython(error);
}
} // namespace
} // namespace tubevote

PYBIND11_MODULE(_core, m)
{
  using namespace tubevote;
  m.doc() = "TubeVote's C++ core: RunPipeline on numpy arrays or files (use the tubevote package)";
  py::class_<Run, std::shared_ptr<Run>>(m, "Run")
    .def_property_readonly("vertices",
                           [](const Run & r) {
                             const auto &          v = r.result.graph->GetVertices();
                             py::array_t<double>   a({ static_cast<py::ssize_t>(v.size()), py::ssize_t{ 3 } });
                             double *              d = a.mutable_data();
                             for (std::size_t i = 0; i < v.size(); ++i)
                               for (unsigned k = 0; k < 3; ++k)
                                 d[3 * i + k] = v[i].Position[k];
                             return a;
                           })
    .def_property_readonly("radii",
                           [](const Run & r) {
                             std::vector<double> radii;
                             for (const auto & v : r.result.graph->GetVertices())
                               radii.push_back(v.Radius);
                             return Column(radii);
                           })
    .def_property_readonly("vertex_labels",
                           [](const Run & r) {
                             std::vector<long long> labels;
                             for (const auto & v : r.result.graph->GetVertices())
                               labels.push_back(v.Label);
                             return Column(labels);
                           })
    .def_property_readonly("edges",
                           [](const Run & r) {
                             const auto &           e = r.result.graph->GetEdges();
                             py::array_t<long long> a({ static_cast<py::ssize_t>(e.size()), py::ssize_t{ 2 } });
                             long long *            d = a.mutable_data();
                             for (std::size_t i = 0; i < e.size(); ++i)
                             {
                               d[2 * i] = static_cast<long long>(e[i].first);
                               d[2 * i + 1] = static_cast<long long>(e[i].second);
                             }
                             return a;
                           })
    .def_property_readonly("branches",
                           [](const Run & r) {
                             py::list out;
                             for (const auto & b : r.result.graph->GetBranches())
                             {
                               std::vector<long long> ids(b.begin(), b.end());
                               out.append(Column(ids));
                             }
                             return out;
                           })
    .def_property_readonly("junctions",
                           [](const Run & r) {
                             const auto             j = r.result.graph->GetJunctions();
                             std::vector<long long> ids(j.begin(), j.end());
                             return Column(ids);
                           })
    .def_property_readonly("endpoints",
                           [](const Run & r) {
                             const auto             e = r.result.graph->GetEndpoints();
                             std::vector<long long> ids(e.begin(), e.end());
                             return Column(ids);
                           })
    .def_property_readonly("thickness", [](const Run & r) { return Column(r.result.thickness); })
    .def_property_readonly("branch_table", &BranchTable)
    .def_property_readonly("component_table", &ComponentTable)
    .def_property_readonly("summary", &Summary)
    .def_property_readonly("accumulation", [](const Run & r) { return MapView<uint32_t>(r.result.maps.accumulation); })
    .def_property_readonly("confidence", [](const Run & r) { return MapView<float>(r.result.maps.confidence); })
    .def_property_readonly("radius", [](const Run & r) { return MapView<float>(r.result.maps.radius); })
    .def("write", &Write, py::arg("folder"), py::arg("input_name"), py::arg("maps"), py::arg("run_id"),
         py::arg("input_path"));
  m.def("centerline_volume", &CenterlineVolume, py::arg("mask"), py::arg("spacing"), py::arg("origin"),
        py::arg("direction"), py::arg("name"), py::arg("params"));
  m.def("centerline_mesh", &CenterlineMesh, py::arg("vertices"), py::arg("faces"), py::arg("name"),
        py::arg("params"));
  m.def("centerline_points", &CenterlinePoints, py::arg("points"), py::arg("normals"), py::arg("name"),
        py::arg("params"));
  m.def("centerline_file", &CenterlineFile, py::arg("path"), py::arg("params"));
  m.def("default_memory_budget", []() { return tubevote::DefaultMemoryBudget(); });
}
