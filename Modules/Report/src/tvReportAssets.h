/*=========================================================================
 *  TubeVote: the report's inlined scripts and style, generated at build
 *  time (CMake/TubeVoteEmbedAssets.cmake) from resources/ and three.js.
 *=========================================================================*/
#ifndef tvReportAssets_h
#define tvReportAssets_h

namespace tubevote
{
namespace report_assets
{
extern const char * const threeVersion;  ///< e.g. "0.170.0"
extern const char * const threeModule;   ///< three.module.min.js (MIT)
extern const char * const orbitControls; ///< examples/jsm/controls/OrbitControls.js (MIT)
extern const char * const reportHtml;    ///< resources/report.html: the body
extern const char * const reportCss;     ///< resources/report.css
extern const char * const reportJs;      ///< resources/report.js: the page (an ES module)
extern const char * const loaderJs;      ///< resources/loader.js: three and report.js as blob: modules
} // namespace report_assets
} // namespace tubevote

#endif
