campaign: {runs: 1}
