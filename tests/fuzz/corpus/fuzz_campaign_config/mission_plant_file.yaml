mission: plant/x500.yaml
sensing: ideal
campaign: {runs: 1, turbulence: false}
