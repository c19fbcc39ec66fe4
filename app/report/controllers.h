// The report's Controllers section (docs/controllers.md, docs/results.md "Controllers"): the
// runs of a campaign with a controller axis (Spec.controller; or any runs whose teams differ),
// side by side per controller, variant and group size: labour division, S(w) of the last window,
// D(k) at the end, Rw time and space early and late, each a mean over runs with its 95 %
// bootstrap interval; and, for the runs with a fault, the recovery after a specialist's loss.
//
//   colours per robot  mean over robots of the colours in its final solution (the last w cycles)
//   specialists        the share of robots whose final solution holds exactly one colour
//   idle               the share holding none
//   all Rw             the share of runs that completed every requested Rw (none stalled)
//   recovered          after the fault, an Rw without the killed robot (app/report/faults.h)
//   adopted            every orphaned colour attracts a survivor again; in cycles after the fault
#ifndef BIOFORAGE_APP_REPORT_CONTROLLERS_H_
#define BIOFORAGE_APP_REPORT_CONTROLLERS_H_

#include <string>

#include "app/report/analyse.h"

namespace bioforage::report {

// A run's controller as the section names it: the controller axis's name, else the team
// (ReportRun::team), then " + VARIANT" for a variant's run.
std::string ControllerLabel(const ReportRun& run);

// The section's markdown; "" unless the runs (input.runs and input.other_controllers) have at
// least two controller labels.
std::string ControllersMarkdown(const ReportInput& input);
// The same, also written to OUT_DIR/controllers.md (docs/results.md copies it) when not empty.
std::string ControllersSection(const ReportInput& input, const std::string& out_dir);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_CONTROLLERS_H_
