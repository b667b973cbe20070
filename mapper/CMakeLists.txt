# evg::mapper (see mapper/README or docs/architecture.md)
