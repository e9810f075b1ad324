%YAML 1.2
---
chassis:
  mass: 1450
