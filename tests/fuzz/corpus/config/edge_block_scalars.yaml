body: |
  mass: 70
ground: >
  slope
