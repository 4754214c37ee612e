mission: {name: inline, sensing: ideal}
campaign: {runs: 1}
