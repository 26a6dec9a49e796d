/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvRunIdFieldData_h
#define tvRunIdFieldData_h

#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <string>

namespace tubevote
{
namespace detail
{
/** The run id of a VTP file (tvRunRecord.h): field data "TubeVoteRunId", a
 * string array of one value; nothing when \a runId is empty. */
inline void
AddRunIdFieldData(vtkPolyData * polyData, const std::string & runId)
{
  if (runId.empty())
    return;
  auto run = vtkSmartPointer<vtkStringArray>::New();
  run->SetName("TubeVoteRunId");
  run->InsertNextValue(runId);
  polyData->GetFieldData()->AddArray(run);
}
} // namespace detail
} // namespace tubevote

#endif
