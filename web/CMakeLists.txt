# The browser dashboard (issue 5): static files plus three.js/uPlot vendored from npm at build time.
