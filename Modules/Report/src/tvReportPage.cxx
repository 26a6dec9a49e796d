/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvReportPage.h"

#include "tvWriteError.h"
#include "tvReportAssets.h"

#include <cerrno>
#include <fstream>

namespace tubevote
{
namespace
{
std::string
Base64(const void * data, std::size_t bytes)
{
  static const char * const table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto *              in = static_cast<const unsigned char *>(data);
  std::string               out;
  out.reserve(4 * ((bytes + 2) / 3));
  std::size_t i = 0;
  for (; i + 2 < bytes; i += 3)
  {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes)
  {
    const unsigned v = (in[i] << 16) | (i + 1 < bytes ? in[i + 1] << 8 : 0);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/** \a key of \a from if present (or null). */
nlohmann::json
Section(const nlohmann::json & from, const char * key)
{
  return from.contains(key) ? from[key] : nlohmann::json();
}

/** JSON inside a <script> element: "</script" or "<!--" would end or
 * unbalance it. '<' appears in JSON only inside strings, where "\u003c" is
 * the same character. */
std::string
ScriptSafe(const std::string & json)
{
  std::string out;
  out.reserve(json.size());
  for (char c : json)
  {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string
EscapeText(const std::string & text)
{
  std::string out;
  for (char c : text)
  {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}
} // namespace

const char *
ReportRendererVersion()
{
  return report_assets::threeVersion;
}

nlohmann::json
MakeReportData(const RunFolder & run, const DisplaySurface * surface, const std::string & surfaceNote)
{
  const nlohmann::json & g = run.graph;
  nlohmann::json         data;
  data["folder"] = run.folder;
  data["units"] = g.value("units", std::string("mm"));
  data["coordinateSystem"] = g.value("coordinateSystem", std::string("LPS"));
  // The graph: positions and radii as flat arrays, branches as vertex ids.
  std::vector<float> positions;
  std::vector<float> radii;
  for (const auto & v : g["vertices"])
  {
    const auto & p = v.at("position");
    positions.insert(positions.end(), { p.at(0).get<float>(), p.at(1).get<float>(), p.at(2).get<float>() });
    radii.push_back(v.value("radius", 0.0f));
  }
  data["vertexCount"] = radii.size();
  data["positions"] = Base64(positions.data(), positions.size() * sizeof(float));
  data["radii"] = Base64(radii.data(), radii.size() * sizeof(float));
  data["edges"] = g["edges"];
  data["branches"] = g["branches"];
  for (const char * key : { "branchMeasurements", "components", "parameters", "run", "extraction", "summary",
                            "timings", "notes" })
    data[key] = Section(g, key);
  data["renderer"] = { { "name", "three.js" }, { "version", report_assets::threeVersion }, { "licence", "MIT" } };

  nlohmann::json s;
  if (surface != nullptr && !surface->positions.empty())
  {
    s["kind"] = surface->IsPoints() ? "points" : "triangles";
    s["positions"] = Base64(surface->positions.data(), surface->positions.size() * sizeof(float));
    s["triangles"] = Base64(surface->triangles.data(), surface->triangles.size() * sizeof(std::uint32_t));
    s["inputCells"] = surface->inputCells;
    s["displayCells"] = surface->IsPoints() ? surface->positions.size() / 3 : surface->triangles.size() / 3;
  }
  else
  {
    s["kind"] = "missing";
  }
  s["source"] = run.inputPath;
  s["note"] = surfaceNote;
  data["surface"] = std::move(s);
  return data;
}

void
WriteReportPage(const nlohmann::json & data, const std::string & path)
{
  const nlohmann::json run = data.value("run", nlohmann::json::object());
  const std::string    title = "TubeVote report: " + (run.is_object() ? run.value("input", std::string("run")) : "run");
  std::string          page;
  page.reserve(1 << 21);
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"generator\" content=\"TubeVote ";
  page += EscapeText(data.value("/run/tubevoteVersion"_json_pointer, std::string()));
  page += "; three.js " + std::string(report_assets::threeVersion) + " (MIT licence)\">\n<title>";
  page += EscapeText(title);
  page += "</title>\n<style>\n";
  page += report_assets::reportCss;
  page += "</style>\n</head>\n<body>\n";
  page += report_assets::reportHtml;
  page += "<script type=\"application/json\" id=\"tv-data\">";
  page += ScriptSafe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  page += "</script>\n";
  // three.js and OrbitControls as text; report.js loads them as modules
  // from blob: URLs (an offline page can import no file).
  page += "<script type=\"text/plain\" id=\"tv-three\">\n";
  page += report_assets::threeModule;
  page += "</script>\n<script type=\"text/plain\" id=\"tv-orbit\">\n";
  page += report_assets::orbitControls;
  page += "</script>\n<script type=\"text/plain\" id=\"tv-app\">\n";
  page += report_assets::reportJs;
  page += "</script>\n<script>\n";
  page += report_assets::loaderJs;
  page += "</script>\n</body>\n</html>\n";

  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(page.data(), static_cast<std::streamsize>(page.size()));
  out.close();
  if (!out)
    ThrowWriteError(path, errno, "cannot write the report");
}
} // namespace tubevote
