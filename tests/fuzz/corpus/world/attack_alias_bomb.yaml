# Attack (issue 10): anchors and aliases (a billion-laughs bomb grows exponentially when expanded).
name: &a straight
cross_section: square
size: 0.60
centerline: &pts
  - [0.0, 0.0, 0.50]
  - [6.0, 0.0, 0.50]
x1: &b [*pts, *pts, *pts, *pts, *pts, *pts, *pts, *pts, *pts]
x2: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
x3: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
x4: [*d, *d, *d, *d, *d, *d, *d, *d, *d]
start:
  position: [-2.5, 0.0, 0.50]
