# evg::metrics (see metrics/README or docs/architecture.md)
