#pragma once

// A Monte Carlo campaign over one mission (docs/montecarlo.md), one header per part: the spec and
// its file, the sampling of a run, the judge, the runner, the statistics, runs.csv and
// the check of a set of shards.
#include "cbfnav/sim/campaign/campaign_spec.h"
#include "cbfnav/sim/campaign/judge.h"
#include "cbfnav/sim/campaign/run_outcome.h"
#include "cbfnav/sim/campaign/runner.h"
#include "cbfnav/sim/campaign/runs_csv.h"
#include "cbfnav/sim/campaign/sampling.h"
#include "cbfnav/sim/campaign/shards.h"
#include "cbfnav/sim/campaign/statistics.h"
