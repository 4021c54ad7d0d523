body: &b
  segments: *b
