//! The AdmittanceController FMU's shared library: every FMI 2.0 and FMI 3.0 function of
//! [`admittance_controller::AdmittanceControllerFmu`] from the export layer.

fmu_export::export_fmi!(admittance_controller::AdmittanceControllerFmu);
