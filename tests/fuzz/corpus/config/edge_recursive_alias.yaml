#set body={a: &x {b: *x}}
body: &x {segments: {trunk: *x}}
