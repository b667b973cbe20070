# evg::evidence: the sensor model, match curve to probability, evidence cones, the consistency
# pass and Prior Probe (docs/sensor-model.md).
evg_module(evidence
  SOURCES src/sensor_model.cpp src/probability.cpp src/evidence.cpp src/evidence_batch.cpp
          src/consistency.cpp src/prior_probe.cpp
  PUBLIC evg::core evg::io
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
