# Monte Carlo campaigns (docs/montecarlo.md), one file per part: the spec and its file, the
# sampling of a run, the judge, the runner, the statistics and runs.csv.
target_sources(cbfnav_sim PRIVATE
  campaign_config.cc
  campaign_spec.cc
  csv_text.cc
  judge.cc
  run_outcome.cc
  runner.cc
  runs_csv.cc
  sampling.cc
  shards.cc
  statistics.cc)
