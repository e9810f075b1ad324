chassis:
  mass: 1450
---
chassis:
  mass: 1500
