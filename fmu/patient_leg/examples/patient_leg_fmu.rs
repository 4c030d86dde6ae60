//! The PatientLeg FMU's shared library: every FMI 2.0 and FMI 3.0 function of
//! [`patient_leg::PatientLegFmu`] from the export layer.

fmu_export::export_fmi!(patient_leg::PatientLegFmu);
