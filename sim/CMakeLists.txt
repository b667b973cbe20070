# evg::sim (see sim/README or docs/architecture.md)
