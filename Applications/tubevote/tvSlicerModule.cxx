/*=========================================================================
 *  TubeVote command line: the 3D Slicer Execution Model description.
 *
 *  Slicer runs a CLI executable with --xml to learn its parameters, then
 *  with --<longflag> value pairs, and --returnparameterfile FILE when the
 *  module declares output values. It reads progress from stdout tags
 *  (<filter-start>, <filter-progress>, <filter-end>), which `tubevote`
 *  prints whenever --returnparameterfile is given (see tvProgress.cxx).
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
  <description><![CDATA[Centerline, radius and branching graph of tubular shapes (vessels, airways, wood knots, scanned tubes) from a segmentation or a surface model, by confidence vote in a normal-accumulation map (Kerautret, Kr&auml;henb&uuml;hl, Debled-Rennesson and Lachaud, ICPR 2016). Works on partial and damaged surfaces (one-sided scans, holes, noise). Give a label map or a model; the only parameter that matters is the largest radius, estimated automatically for label maps.]]></description>
  <version>)" TUBEVOTE_VERSION R"(</version>
  <documentation-url>https://github.com/tubevote/tubevote</documentation-url>
  <license>Apache License 2.0</license>
  <contributor>TubeVote developers</contributor>
  <acknowledgements><![CDATA[Method: B. Kerautret, A. Kr&auml;henb&uuml;hl, I. Debled-Rennesson, J.-O. Lachaud, "Centerline detection on partial mesh scans by confidence vote in accumulation map", ICPR 2016. Built on ITK and VTK.]]></acknowledgements>
  <parameters>
    <label>Input</label>
    <description><![CDATA[A segmentation (label map) or a surface model: give one of the two.]]></description>
    <image type="label">
      <name>inputVolume</name>
      <label>Input label map</label>
      <longflag>input-volume</longflag>
      <channel>input</channel>
      <description><![CDATA[Segmented volume; the foreground is every non-zero voxel unless a label is given.]]></description>
    </image>
    <geometry type="model">
      <name>inputModel</name>
      <label>Input model</label>
      <longflag>input-model</longflag>
      <channel>input</channel>
      <description><![CDATA[Surface mesh, closed or partial (scans).]]></description>
    </geometry>
  </parameters>
  <parameters>
    <label>Parameters</label>
    <description><![CDATA[Distances in mm.]]></description>
    <double>
      <name>rmax</name>
      <label>Largest radius (mm)</label>
      <longflag>rmax</longflag>
      <description><![CDATA[Largest tube radius r_max in mm. 0: estimated from the label map (1.2 x the largest inscribed ball). Required for models.]]></description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1000</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <double>
      <name>confidenceThreshold</name>
      <label>Confidence threshold</label>
      <longflag>confidence-threshold</longflag>
      <description><![CDATA[Centerline voxels have at least this confidence (votes / accumulation).]]></description>
      <default>0.5</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1</maximum>
        <step>0.05</step>
      </constraints>
    </double>
    <string>
      <name>label</name>
      <label>Label value</label>
      <longflag>label</longflag>
      <description><![CDATA[Label map: the label to process (empty: every non-zero voxel).]]></description>
      <default></default>
    </string>
  </parameters>
  <parameters>
    <label>Output</label>
    <description><![CDATA[The centerline as curves and as a model, and the maps.]]></description>
    <pointfile fileExtensions=".mrk.json" coordinateSystem="lps">
      <name>outputCurve</name>
      <label>Centerline curves</label>
      <longflag>output-curve</longflag>
      <channel>output</channel>
      <description><![CDATA[One markups curve per branch, with a Radius measurement per control point.]]></description>
    </pointfile>
    <geometry type="model" fileExtensions=".vtp">
      <name>outputModel</name>
      <label>Centerline model</label>
      <longflag>output-model</longflag>
      <channel>output</channel>
      <description><![CDATA[Polylines, one per branch, with point data Radius.]]></description>
    </geometry>
    <image>
      <name>outputConfidence</name>
      <label>Confidence map</label>
      <longflag>output-confidence</longflag>
      <channel>output</channel>
      <description><![CDATA[Confidence in [0, 1] on the input grid.]]></description>
    </image>
    <image>
      <name>outputRadius</name>
      <label>Radius map</label>
      <longflag>output-radius</longflag>
      <channel>output</channel>
      <description><![CDATA[Radius estimate in mm on the input grid.]]></description>
    </image>
    <image>
      <name>outputAccumulation</name>
      <label>Accumulation map</label>
      <longflag>output-accumulation</longflag>
      <channel>output</channel>
      <description><![CDATA[Number of normal rays crossing each voxel.]]></description>
    </image>
    <directory>
      <name>outputDir</name>
      <label>Output folder</label>
      <longflag>output-dir</longflag>
      <channel>output</channel>
      <description><![CDATA[Folder for all outputs (JSON, VTP, SWC, NRRD); default: a folder next to the working directory.]]></description>
    </directory>
  </parameters>
  <parameters>
    <label>Results</label>
    <description><![CDATA[Values returned to Slicer.]]></description>
    <integer>
      <name>vertexCount</name>
      <label>Vertices</label>
      <channel>output</channel>
      <description><![CDATA[Number of graph vertices.]]></description>
    </integer>
    <integer>
      <name>branchCount</name>
      <label>Branches</label>
      <channel>output</channel>
      <description><![CDATA[Number of branches.]]></description>
    </integer>
    <double>
      <name>totalLength</name>
      <label>Total length (mm)</label>
      <channel>output</channel>
      <description><![CDATA[Sum of the edge lengths.]]></description>
    </double>
    <double>
      <name>rmaxUsed</name>
      <label>r_max used (mm)</label>
      <channel>output</channel>
      <description><![CDATA[The largest radius the run used (given or estimated).]]></description>
    </double>
  </parameters>
</executable>
)";
}
} // namespace tubevote
