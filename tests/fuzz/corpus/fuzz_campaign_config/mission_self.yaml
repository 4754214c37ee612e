mission: fuzz_campaign.yaml
campaign: {runs: 1}
