/*=========================================================================
 *  TubeVote command line: the 3D Slicer Execution Model (SEM) description.
 *
 *  How 3D Slicer runs an executable CLI module (SlicerExecutionModel
 *  ModuleDescriptionParser/ModuleDescriptionParser.cxx, ModuleDescription.cxx;
 *  Slicer Base/QTCLI/vtkSlicerCLIModuleLogic.cxx, qSlicerUtils.cxx):
 *   - discovery: every file without a '.' in its name (Linux/macOS) in a
 *     module path is run as `FILE --xml`; the XML printed on stdout is parsed
 *     by ModuleDescriptionParser. A parse error drops the module. So
 *     `tubevote --xml` and `tubevote centerline --xml` print the same text,
 *     and Applications/Slicer/TubeVoteCenterline runs `tubevote centerline`.
 *   - execution: `FILE [--returnparameterfile TMP.params] --<longflag> value
 *     ...`; no subcommand. --returnparameterfile is added when the module
 *     declares return parameters (channel "output" and neither flag,
 *     longflag nor index); after the run Slicer reads TMP.params as lines
 *     `name = value`. --processinformationaddress is only passed to shared
 *     object (in-process) modules, never to executables.
 *   - progress of an executable: Slicer reads the child's stdout pipe
 *     (itksysProcess) and takes the last complete
 *     `<filter-progress>F</filter-progress>` (F in [0, 1], the overall
 *     progress), optionally `<filter-stage-progress>`, and the
 *     `<filter-name>`/`<filter-comment>` of `<filter-start>` blocks as the
 *     status text; the tags are removed from the shown output. This is the
 *     same text itk::PluginFilterWatcher prints. `tubevote` prints these tags
 *     (tvProgress.cxx) whenever --returnparameterfile or --slicer-progress is
 *     given.
 *
 *  Rules of the parser this description follows (checked by
 *  Testing/Slicer/tvSlicerModuleTest.cxx against
 *  Applications/Slicer/ModuleDescription-subset.xsd):
 *   - <name> and <longflag> contain only letters, digits and '_' and start
 *     with a letter or '_': no '-', so the long flags are the camelCase
 *     aliases of the CLI options (--inputVolume = --input-volume, ...);
 *   - attributes are checked per tag: image {type: scalar|label|..., fileExtensions,
 *     hidden, reference, multiple}; geometry {type: model|fiberbundle,
 *     fileExtensions, multiple, aggregate}; pointfile {fileExtensions,
 *     coordinateSystem: lps|ras|ijk (lower case), multiple}; directory {multiple};
 *   - CDATA is not entity-decoded: text is plain UTF-8.
 *=========================================================================*/
#include "tvCenterlineCommand.h"
#include "tvVersion.h"

namespace tubevote
{
std::string
SlicerModuleDescription()
{
  return R"(<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Vascular Modeling</category>
  <title>TubeVote Centerline</title>
  <description><![CDATA[Centerline, radius and branching graph of tubular shapes (vessels, airways, wood knots, scanned tubes) from a segmentation or a surface model, by confidence vote in a normal-accumulation map (Kerautret, Krähenbühl, Debled-Rennesson and Lachaud, ICPR 2016). Works on partial and damaged surfaces (one-sided scans, holes, noise). Give a label map or a model; the only parameter that matters is the largest radius, estimated automatically for label maps.]]></description>
  <version>)" TUBEVOTE_VERSION R"(</version>
  <documentation-url>https://github.com/tubevote/tubevote</documentation-url>
  <license>Apache License 2.0</license>
  <contributor>TubeVote developers</contributor>
  <acknowledgements><![CDATA[Method: B. Kerautret, A. Krähenbühl, I. Debled-Rennesson, J.-O. Lachaud, "Centerline detection on partial mesh scans by confidence vote in accumulation map", ICPR 2016. Built on ITK and VTK.]]></acknowledgements>
  <parameters>
    <label>Input</label>
    <description><![CDATA[A segmentation (label map) or a surface model: give one of the two.]]></description>
    <image type="label" fileExtensions=".nrrd">
      <name>inputVolume</name>
      <longflag>inputVolume</longflag>
      <description><![CDATA[Segmented volume; the foreground is every non-zero voxel unless a label is given.]]></description>
      <label>Input label map</label>
      <channel>input</channel>
    </image>
    <geometry type="model" fileExtensions=".vtp">
      <name>inputModel</name>
      <longflag>inputModel</longflag>
      <description><![CDATA[Surface mesh, closed or partial (scans).]]></description>
      <label>Input model</label>
      <channel>input</channel>
    </geometry>
  </parameters>
  <parameters>
    <label>Parameters</label>
    <description><![CDATA[Distances in mm.]]></description>
    <double>
      <name>rmax</name>
      <longflag>rmax</longflag>
      <description><![CDATA[Largest tube radius r_max in mm. 0: estimated from the label map (1.2 x the largest inscribed ball). Required for models.]]></description>
      <label>Largest radius (mm)</label>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1000</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <double>
      <name>confidenceThreshold</name>
      <longflag>confidenceThreshold</longflag>
      <description><![CDATA[Centerline voxels have at least this confidence (votes / accumulation).]]></description>
      <label>Confidence threshold</label>
      <default>0.5</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1</maximum>
        <step>0.05</step>
      </constraints>
    </double>
    <string>
      <name>label</name>
      <longflag>label</longflag>
      <description><![CDATA[Label map: the label to process (empty: every non-zero voxel).]]></description>
      <label>Label value</label>
      <default></default>
    </string>
  </parameters>
  <parameters>
    <label>Output</label>
    <description><![CDATA[The centerline as curves and as a model, the maps and the branch label map.]]></description>
    <pointfile fileExtensions=".mrk.json" coordinateSystem="lps">
      <name>outputCurve</name>
      <longflag>outputCurve</longflag>
      <description><![CDATA[Markups curves of the branches, with a Radius measurement per control point.]]></description>
      <label>Centerline curves</label>
      <channel>output</channel>
    </pointfile>
    <geometry type="model" fileExtensions=".vtp">
      <name>outputModel</name>
      <longflag>outputModel</longflag>
      <description><![CDATA[Polylines, one per branch, with point data Radius.]]></description>
      <label>Centerline model</label>
      <channel>output</channel>
    </geometry>
    <image type="label" fileExtensions=".nrrd">
      <name>labelmapOut</name>
      <longflag>labelmapOut</longflag>
      <description><![CDATA[Foreground voxels labelled with the id + 1 of the branch nearest to them (0: background or no branch within reach).]]></description>
      <label>Branch label map</label>
      <channel>output</channel>
    </image>
    <image fileExtensions=".nrrd">
      <name>outputConfidence</name>
      <longflag>outputConfidence</longflag>
      <description><![CDATA[Confidence in [0, 1] over the input volume (on its grid; an anisotropic grid at its finest spacing).]]></description>
      <label>Confidence map</label>
      <channel>output</channel>
    </image>
    <image fileExtensions=".nrrd">
      <name>outputRadius</name>
      <longflag>outputRadius</longflag>
      <description><![CDATA[Radius estimate in mm over the input volume (on its grid; an anisotropic grid at its finest spacing).]]></description>
      <label>Radius map</label>
      <channel>output</channel>
    </image>
    <image fileExtensions=".nrrd">
      <name>outputAccumulation</name>
      <longflag>outputAccumulation</longflag>
      <description><![CDATA[Number of normal rays crossing each voxel.]]></description>
      <label>Accumulation map</label>
      <channel>output</channel>
    </image>
    <directory>
      <name>outputDir</name>
      <longflag>outputDir</longflag>
      <description><![CDATA[Optional folder for all the files (centerline JSON, VTP, SWC, markups and NRRD maps); empty: a temporary folder.]]></description>
      <label>Output folder</label>
    </directory>
  </parameters>
  <parameters>
    <label>Results</label>
    <description><![CDATA[Values returned to Slicer.]]></description>
    <integer>
      <name>vertexCount</name>
      <description><![CDATA[Number of graph vertices.]]></description>
      <label>Vertices</label>
      <channel>output</channel>
    </integer>
    <integer>
      <name>branchCount</name>
      <description><![CDATA[Number of branches.]]></description>
      <label>Branches</label>
      <channel>output</channel>
    </integer>
    <double>
      <name>totalLength</name>
      <description><![CDATA[Sum of the edge lengths.]]></description>
      <label>Total length (mm)</label>
      <channel>output</channel>
    </double>
    <double>
      <name>rmaxUsed</name>
      <description><![CDATA[The largest radius the run used (given or estimated; with the label value all, the largest of the labels' radii).]]></description>
      <label>r_max used (mm)</label>
      <channel>output</channel>
    </double>
  </parameters>
</executable>
)";
}
} // namespace tubevote
