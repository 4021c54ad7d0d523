# a quoted string where a bool is expected
contact:
  enabled: "true"
