# Benchmarks against peers, outside the product: each is built only when its peer is found.
add_subdirectory(peers)
