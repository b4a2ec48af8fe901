# Merge keys (<<) pull keys in from elsewhere; the schema readers must see every key written out.
name: merged
cross_section: square
size: 0.60
centerline:
  - [0.0, 0.0, 0.50]
  - [6.0, 0.0, 0.50]
start:
  <<: {position: [-2.5, 0.0, 0.50]}
