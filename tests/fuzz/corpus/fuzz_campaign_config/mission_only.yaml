mission: setting1.yaml
