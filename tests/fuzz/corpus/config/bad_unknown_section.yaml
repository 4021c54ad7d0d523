# unknown section, nothing close
body:
  mass: 80
weather: sunny
