---
body: {mass: 70}
---
body: {mass: 71}
...
