/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvVolumeInput_h
#define tvVolumeInput_h

#include "tvPipeline.h"

#include <string>

namespace tubevote
{
/** \brief Reads a segmented volume file (mask, label map or level set:
 * .nrrd, .nii.gz, .mha, ...) into a PipelineInput, as `tubevote centerline`
 * and Python's tubevote.centerline(path) read it.
 *
 * The header is checked first: a readable image, 3-D, one component per
 * voxel. A float or double image needs a threshold or a label in
 * `parameters` (a level set has no "non-zero" foreground). The file is then
 * read in its own pixel type (8-, 16- and 32-bit integers; float, double
 * and 64-bit integers as float) and turned into the mask of its foreground
 * under the parameters' foreground rule (MakeMaskVolumeInput: 1 byte a voxel
 * of the foreground's box, no float copy) or, with `keepValues`, cropped to
 * its ForegroundBox as float (MakeVolumeInput: what the branch label map and
 * the picture of a label map need); the whole image is freed before the
 * function returns.
 *
 * - path: the file; the input's name in messages and in the result;
 * - parameters: the label, threshold and inside rule (the rest is unused);
 * - thresholdOption: how the caller spells the threshold option in the
 *   float-image message, e.g. "--threshold X (and --inside below|above)".
 *
 * Throws InputError (one line naming the file) for a missing file, a
 * folder, an unreadable header, a bad geometry or incomplete data
 * (ReadImageHeader), a non-3-D or multi-component image or an empty
 * foreground, and UsageError for a float image without threshold or
 * label: "<path>: a floating-point image needs <thresholdOption>".
 *
 * \sa MakeVolumeInput, ReadImageHeader, ReadImageFile
 */
PipelineInput
ReadVolumeInput(const std::string & path, const PipelineParameters & parameters, const std::string & thresholdOption,
                bool keepValues = false);
} // namespace tubevote

#endif
