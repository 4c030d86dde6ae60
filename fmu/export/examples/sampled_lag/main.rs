//! The `SampledLag` test FMU: `cargo build -p fmu_export --example sampled_lag`
//! gives `libsampled_lag.so` with every FMI 2.0 and FMI 3.0 function.

fmu_export::export_fmi!(fmu_export::sampled_lag::SampledLag);
